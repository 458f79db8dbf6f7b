# tiago::navigation — the seed's proportional controller and the path
# follower. No DDS.
add_library(tiago_navigation_lib STATIC controller.cpp)
add_library(tiago::navigation ALIAS tiago_navigation_lib)
target_link_libraries(tiago_navigation_lib PUBLIC tiago::common Eigen3::Eigen)
tiago_warnings(tiago_navigation_lib)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(navigation_unit_tests
    SOURCES test/controller_test.cpp
    LIBS tiago::navigation
    LABELS "unit;navigation" TIMEOUT 60)
endif()
