cmake_minimum_required(VERSION 3.22)
project(tiago_kitchen VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Warnings are errors in CI (CI=true), so that the build stays clean.
if("$ENV{CI}" STREQUAL "true")
  set(tiago_werror_default ON)
else()
  set(tiago_werror_default OFF)
endif()
option(TIAGO_WERROR "Treat warnings as errors" ${tiago_werror_default})
option(TIAGO_BUILD_TESTS "Build the tests and benchmarks" ON)

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# Warnings for the project's own code (generated code is left alone).
function(tiago_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(TIAGO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(TIAGO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  find_package(benchmark REQUIRED)
  include(GoogleTest)
endif()

# The compile definitions a target of the project may ask for by name:
# SOURCE_DIR and BUILD_DIR (the trees, for data files and the built
# programs), DEFINES (the path of each program a test or bench starts,
# say) and DEPENDS (those programs, built first).
set(tiago_target_flags SOURCE_DIR BUILD_DIR)
set(tiago_target_lists DEFINES DEPENDS)
function(tiago_target_options target)
  cmake_parse_arguments(ARG "${tiago_target_flags}" "" "${tiago_target_lists}" ${ARGN})
  if(ARG_SOURCE_DIR)
    target_compile_definitions(${target} PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  endif()
  if(ARG_BUILD_DIR)
    target_compile_definitions(${target} PRIVATE TIAGO_BUILD_DIR="${PROJECT_BINARY_DIR}")
  endif()
  if(ARG_DEFINES)
    target_compile_definitions(${target} PRIVATE ${ARG_DEFINES})
  endif()
  if(ARG_DEPENDS)
    add_dependencies(${target} ${ARG_DEPENDS})
  endif()
  tiago_warnings(${target})
endfunction()

# The arguments of tiago_target_options among a call's parsed ones (the
# variables ARG_<keyword>), in `out`.
macro(tiago_forward_options out)
  set(${out} "")
  foreach(flag IN LISTS tiago_target_flags)
    if(ARG_${flag})
      list(APPEND ${out} ${flag})
    endif()
  endforeach()
  foreach(key IN LISTS tiago_target_lists)
    if(ARG_${key})
      list(APPEND ${out} ${key} ${ARG_${key}})
    endif()
  endforeach()
endmacro()

# A static library of the project with its alias tiago::ALIAS:
#   tiago_library(target ALIAS name SOURCES ... [PUBLIC ...] [PRIVATE ...]
#                 [SYSTEM_INCLUDES ...] [tiago_target_options' arguments])
# The project's root is on its include path (#include "common/...").
function(tiago_library target)
  set(lists SOURCES PUBLIC PRIVATE SYSTEM_INCLUDES ${tiago_target_lists})
  cmake_parse_arguments(ARG "${tiago_target_flags}" "ALIAS" "${lists}" ${ARGN})
  add_library(${target} STATIC ${ARG_SOURCES})
  add_library(tiago::${ARG_ALIAS} ALIAS ${target})
  target_include_directories(${target} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  if(ARG_SYSTEM_INCLUDES)
    target_include_directories(${target} SYSTEM PRIVATE ${ARG_SYSTEM_INCLUDES})
  endif()
  tiago_forward_options(options)
  tiago_target_options(${target} ${options})
endfunction()

# A program of the project (a tool, a bench):
#   tiago_executable(target SOURCES ... LIBS ... [tiago_target_options' arguments])
function(tiago_executable target)
  cmake_parse_arguments(ARG "${tiago_target_flags}" "" "SOURCES;LIBS;${tiago_target_lists}" ${ARGN})
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  tiago_forward_options(options)
  tiago_target_options(${target} ${options})
endfunction()

# A service's DDS adapter, tiago::NAME_node (SOURCES, linking LIBS), and
# its executable tiago_NAME from the folder's main.cpp.
function(tiago_service name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  tiago_library(tiago_${name}_node ALIAS ${name}_node SOURCES ${ARG_SOURCES} PUBLIC ${ARG_LIBS})
  tiago_executable(tiago_${name} SOURCES main.cpp LIBS tiago::${name}_node)
endfunction()

# Registers a GoogleTest executable with ctest: every test gets the labels
# (kind: unit or integration, plus its module) and a timeout.
#   tiago_add_gtest(target SOURCES ... LIBS ... LABELS ... [TIMEOUT s]
#                   [tiago_target_options' arguments])
function(tiago_add_gtest target)
  cmake_parse_arguments(ARG "${tiago_target_flags}" "TIMEOUT" "SOURCES;LIBS;LABELS;${tiago_target_lists}" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  tiago_forward_options(options)
  tiago_executable(${target} SOURCES ${ARG_SOURCES} LIBS ${ARG_LIBS} GTest::gtest_main ${options})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 30)
  # gtest_discover_tests flattens a list given in PROPERTIES, so labels
  # (a list) are set by a script that ctest runs after discovery.
  set(props ${CMAKE_CURRENT_BINARY_DIR}/${target}_properties.cmake)
  file(WRITE ${props}
    "if(${target}_TESTS)\n"
    "  set_tests_properties(\${${target}_TESTS} PROPERTIES LABELS \"${ARG_LABELS}\"\n"
    "    TIMEOUT ${ARG_TIMEOUT} ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${props})
endfunction()

add_subdirectory(idl)
add_subdirectory(common)
add_subdirectory(simulator)
add_subdirectory(services/mapping)
add_subdirectory(services/planning)
add_subdirectory(services/navigation)
add_subdirectory(services/manipulation)
add_subdirectory(services/perception)
add_subdirectory(services/bt)
if(TIAGO_BUILD_TESTS)
  add_subdirectory(tests)
endif()
