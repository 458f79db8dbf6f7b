# tiago::manipulation — inverse kinematics of the torso and arm, and grasp
# targets, on the robot description. No DDS.
add_library(tiago_manipulation_lib STATIC
  ik.cpp)
add_library(tiago::manipulation ALIAS tiago_manipulation_lib)
target_link_libraries(tiago_manipulation_lib PUBLIC tiago::robot tiago::common Eigen3::Eigen)
target_compile_features(tiago_manipulation_lib PUBLIC cxx_std_20)
tiago_warnings(tiago_manipulation_lib)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(manipulation_unit_tests
    SOURCES test/ik_test.cpp
    LIBS tiago::manipulation
    LABELS "unit;manipulation" TIMEOUT 60)
endif()
