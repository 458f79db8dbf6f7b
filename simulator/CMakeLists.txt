# tiago::sim_world — world file, ray casting and the ray-cast sensors. Pure
# geometry on Eigen: no Simbody, no DDS.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
tiago_library(tiago_sim_world ALIAS sim_world
  SOURCES kinematic_robot.cpp contact.cpp raycast.cpp sensors.cpp world.cpp
  PUBLIC tiago::common tiago::robot Eigen3::Eigen
  PRIVATE ${OpenCV_LIBS}
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS}
  SOURCE_DIR)

# tiago::sim_physics — contact physics of the objects on Simbody.
find_package(Simbody 3.7 REQUIRED CONFIG)
tiago_library(tiago_sim_physics ALIAS sim_physics
  SOURCES object_physics.cpp
  PUBLIC tiago::sim_world
  PRIVATE SimTKsimbody SimTKmath SimTKcommon
  SYSTEM_INCLUDES ${Simbody_INCLUDE_DIR})
# Debian's Simbody was built without NDEBUG and its headers change layout
# with it: a Release-style -DNDEBUG crashes in realizeTopology().
target_compile_options(tiago_sim_physics PRIVATE -UNDEBUG)
# Simbody's index types make operator== ambiguous under C++20's reversed
# comparisons: these files are C++17 (the last -std option wins).
set_source_files_properties(object_physics.cpp robot_multibody.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")

# tiago::sim_core — the simulated robot in its world (no DDS).
tiago_library(tiago_sim_core ALIAS sim_core SOURCES simulation.cpp PUBLIC tiago::sim_world tiago::sim_physics)

if(TIAGO_BUILD_TESTS)
  # robot_multibody.cpp, the robot as a Simbody tree, only checks the
  # kinematics the services use: it is built into its test alone.
  tiago_add_gtest(simulator_physics_tests
    SOURCES test/object_physics_test.cpp test/robot_multibody_test.cpp robot_multibody.cpp
    LIBS tiago::sim_physics SimTKsimbody SimTKmath SimTKcommon
    LABELS "unit;simulator" TIMEOUT 120 SOURCE_DIR)
  target_include_directories(simulator_physics_tests SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
  target_compile_options(simulator_physics_tests PRIVATE -UNDEBUG)
  tiago_add_gtest(simulator_unit_tests
    SOURCES test/sensors_test.cpp test/simulation_test.cpp test/kinematic_robot_test.cpp test/contact_test.cpp
            test/world_test.cpp
    LIBS tiago::sim_core
    LABELS "unit;simulator" TIMEOUT 60 SOURCE_DIR)
endif()

# tiago::sim_node — the DDS adapter, and the tiago_sim executable.
tiago_service(sim SOURCES sim_node.cpp LIBS tiago::sim_core tiago::dds)
