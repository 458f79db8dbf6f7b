# tiago::navigation — the seed's proportional controller, the path follower,
# the guard and the Navigator that decides each tick. No DDS.
tiago_library(tiago_navigation_lib ALIAS navigation
  SOURCES controller.cpp navigator.cpp obstacle_guard.cpp
  PUBLIC tiago::common tiago::mapping Eigen3::Eigen)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(navigation_unit_tests
    SOURCES test/controller_test.cpp test/navigator_test.cpp test/obstacle_guard_test.cpp
    LIBS tiago::navigation tiago::planning
    LABELS "unit;navigation" TIMEOUT 60)
endif()

# tiago::navigation_node — the DDS adapter, and the tiago_navigation
# executable; tiago_route, the exploration route's tool, beside it.
tiago_service(navigation SOURCES navigation_node.cpp route.cpp
  LIBS tiago::navigation tiago::dds tiago::robot tiago::places)
tiago_executable(tiago_route SOURCES route_main.cpp LIBS tiago::navigation_node)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(navigation_route_tests
    SOURCES test/route_test.cpp
    LIBS tiago::navigation_node tiago::planning tiago::eval
    LABELS "unit;navigation" TIMEOUT 60 SOURCE_DIR)
endif()
