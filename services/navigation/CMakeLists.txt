# tiago::navigation — the seed's proportional controller, the path follower,
# the guard and the Navigator that decides each tick. No DDS.
add_library(tiago_navigation_lib STATIC controller.cpp navigator.cpp obstacle_guard.cpp)
add_library(tiago::navigation ALIAS tiago_navigation_lib)
target_link_libraries(tiago_navigation_lib PUBLIC tiago::common tiago::mapping Eigen3::Eigen)
tiago_warnings(tiago_navigation_lib)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(navigation_unit_tests
    SOURCES test/controller_test.cpp test/navigator_test.cpp test/obstacle_guard_test.cpp
    LIBS tiago::navigation tiago::planning
    LABELS "unit;navigation" TIMEOUT 60)
endif()

# tiago::navigation_node — the DDS adapter, and the tiago_navigation executable.
add_library(tiago_navigation_node STATIC navigation_node.cpp route.cpp)
add_library(tiago::navigation_node ALIAS tiago_navigation_node)
target_link_libraries(tiago_navigation_node PUBLIC tiago::navigation tiago::dds tiago::robot tiago::places)
tiago_warnings(tiago_navigation_node)

add_executable(tiago_navigation main.cpp)
target_link_libraries(tiago_navigation PRIVATE tiago::navigation_node)
tiago_warnings(tiago_navigation)

add_executable(tiago_route route_main.cpp)
target_link_libraries(tiago_route PRIVATE tiago::navigation_node)
tiago_warnings(tiago_route)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(navigation_route_tests
    SOURCES test/route_test.cpp
    LIBS tiago::navigation_node tiago::planning tiago::eval
    LABELS "unit;navigation" TIMEOUT 60)
  target_compile_definitions(navigation_route_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
