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

# Registers a GoogleTest executable with ctest: every test gets the labels
# (kind: unit or integration, plus its module) and a timeout.
function(tiago_add_gtest target)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  add_executable(${target} ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  tiago_warnings(${target})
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
