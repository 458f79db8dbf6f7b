# tiago::planning — A*, path shortening and the OMPL planners on the
# configuration space. No DDS.
find_package(ompl REQUIRED)
tiago_library(tiago_planning_lib ALIAS planning
  SOURCES astar.cpp ompl_planner.cpp path_shortening.cpp planner.cpp traversability.cpp
  PUBLIC tiago::common Eigen3::Eigen
  PRIVATE ${OMPL_LIBRARIES}
  SYSTEM_INCLUDES ${OMPL_INCLUDE_DIRS})

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(planning_unit_tests
    SOURCES test/astar_test.cpp test/path_shortening_test.cpp test/planner_test.cpp
    LIBS tiago::planning tiago::eval tiago::mapping
    LABELS "unit;planning" TIMEOUT 120 SOURCE_DIR)
endif()

# tiago::planning_node — the DDS adapter, and the tiago_planning executable.
tiago_service(planning SOURCES planning_node.cpp LIBS tiago::planning tiago::dds)
