# tiago::planning — A*, path shortening and the OMPL planners on the
# configuration space. No DDS.
find_package(ompl REQUIRED)
add_library(tiago_planning_lib STATIC
  astar.cpp
  ompl_planner.cpp
  path_shortening.cpp
  planner.cpp
  traversability.cpp)
add_library(tiago::planning ALIAS tiago_planning_lib)
target_link_libraries(tiago_planning_lib PUBLIC tiago::common Eigen3::Eigen PRIVATE ${OMPL_LIBRARIES})
target_include_directories(tiago_planning_lib SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
tiago_warnings(tiago_planning_lib)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(planning_unit_tests
    SOURCES test/astar_test.cpp test/path_shortening_test.cpp test/planner_test.cpp
    LIBS tiago::planning tiago::eval tiago::mapping
    LABELS "unit;planning" TIMEOUT 120)
  target_compile_definitions(planning_unit_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# tiago::planning_node — the DDS adapter, and the tiago_planning executable.
add_library(tiago_planning_node STATIC planning_node.cpp)
add_library(tiago::planning_node ALIAS tiago_planning_node)
target_link_libraries(tiago_planning_node PUBLIC tiago::planning tiago::dds)
tiago_warnings(tiago_planning_node)

add_executable(tiago_planning main.cpp)
target_link_libraries(tiago_planning PRIVATE tiago::planning_node)
tiago_warnings(tiago_planning)
