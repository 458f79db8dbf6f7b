# tiago::manipulation — inverse kinematics of the torso and arm, grasp
# targets, the scene the arm knows and the checks and plans of its motions
# against it, and the steps of each request, on the robot description. No DDS.
find_package(ompl REQUIRED)
tiago_library(tiago_manipulation_lib ALIAS manipulation
  SOURCES arm_scene.cpp ik.cpp joint_planner.cpp motion_check.cpp task.cpp
  PUBLIC tiago::robot tiago::places tiago::common Eigen3::Eigen
  PRIVATE ${OMPL_LIBRARIES}
  SYSTEM_INCLUDES ${OMPL_INCLUDE_DIRS})

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(manipulation_unit_tests
    SOURCES test/ik_test.cpp test/arm_scene_test.cpp test/motion_check_test.cpp test/joint_planner_test.cpp
    LIBS tiago::manipulation
    LABELS "unit;manipulation" TIMEOUT 60)
  # The tasks against the simulator's own robot and jars, in-process.
  tiago_add_gtest(manipulation_sim_tests
    SOURCES test/task_test.cpp
    LIBS tiago::manipulation tiago::sim_core
    LABELS "unit;manipulation" TIMEOUT 120 SOURCE_DIR)
endif()

# tiago::manipulation_node — the DDS adapter, and the tiago_manipulation executable.
tiago_service(manipulation SOURCES manipulation_node.cpp LIBS tiago::manipulation tiago::dds)
