# tiago::manipulation — inverse kinematics of the torso and arm, grasp
# targets, the scene the arm knows and the checks and plans of its motions
# against it, and the steps of each request, on the robot description. No DDS.
find_package(ompl REQUIRED)
add_library(tiago_manipulation_lib STATIC
  arm_scene.cpp
  ik.cpp
  joint_planner.cpp
  motion_check.cpp
  task.cpp)
add_library(tiago::manipulation ALIAS tiago_manipulation_lib)
target_link_libraries(tiago_manipulation_lib PUBLIC tiago::robot tiago::places tiago::common Eigen3::Eigen
  PRIVATE ${OMPL_LIBRARIES})
target_include_directories(tiago_manipulation_lib SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_compile_features(tiago_manipulation_lib PUBLIC cxx_std_20)
tiago_warnings(tiago_manipulation_lib)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(manipulation_unit_tests
    SOURCES test/ik_test.cpp test/arm_scene_test.cpp test/motion_check_test.cpp test/joint_planner_test.cpp
    LIBS tiago::manipulation
    LABELS "unit;manipulation" TIMEOUT 60)
  # The tasks against the simulator's own robot and jars, in-process.
  tiago_add_gtest(manipulation_sim_tests
    SOURCES test/task_test.cpp
    LIBS tiago::manipulation tiago::sim_core
    LABELS "unit;manipulation" TIMEOUT 120)
  target_compile_definitions(manipulation_sim_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# tiago::manipulation_node — the DDS adapter, and the tiago_manipulation executable.
add_library(tiago_manipulation_node STATIC manipulation_node.cpp)
add_library(tiago::manipulation_node ALIAS tiago_manipulation_node)
target_link_libraries(tiago_manipulation_node PUBLIC tiago::manipulation tiago::dds)
tiago_warnings(tiago_manipulation_node)

add_executable(tiago_manipulation main.cpp)
target_link_libraries(tiago_manipulation PRIVATE tiago::manipulation_node)
tiago_warnings(tiago_manipulation)
