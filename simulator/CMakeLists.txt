# tiago::sim_world — world file, ray casting and the ray-cast sensors. Pure
# geometry on Eigen: no Simbody, no DDS.
add_library(tiago_sim_world STATIC
  kinematic_robot.cpp
  contact.cpp
  raycast.cpp
  sensors.cpp
  world.cpp)
add_library(tiago::sim_world ALIAS tiago_sim_world)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
target_link_libraries(tiago_sim_world PUBLIC tiago::common tiago::robot Eigen3::Eigen PRIVATE ${OpenCV_LIBS})
target_include_directories(tiago_sim_world SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(tiago_sim_world PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tiago_warnings(tiago_sim_world)

# tiago::sim_physics — contact physics of the objects on Simbody.
find_package(Simbody 3.7 REQUIRED CONFIG)
add_library(tiago_sim_physics STATIC object_physics.cpp robot_multibody.cpp)
add_library(tiago::sim_physics ALIAS tiago_sim_physics)
target_link_libraries(tiago_sim_physics PUBLIC tiago::sim_world PRIVATE SimTKsimbody SimTKmath SimTKcommon)
target_include_directories(tiago_sim_physics SYSTEM PRIVATE ${Simbody_INCLUDE_DIR})
# Debian's Simbody was built without NDEBUG and its headers change layout
# with it: a Release-style -DNDEBUG crashes in realizeTopology().
target_compile_options(tiago_sim_physics PRIVATE -UNDEBUG)
# Simbody's index types make operator== ambiguous under C++20's reversed
# comparisons: this one file is C++17 (the last -std option wins).
set_source_files_properties(object_physics.cpp robot_multibody.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
tiago_warnings(tiago_sim_physics)

# tiago::sim_core — the simulated robot in its world (no DDS).
add_library(tiago_sim_core STATIC simulation.cpp)
add_library(tiago::sim_core ALIAS tiago_sim_core)
target_link_libraries(tiago_sim_core PUBLIC tiago::sim_world tiago::sim_physics)
tiago_warnings(tiago_sim_core)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(simulator_physics_tests
    SOURCES test/object_physics_test.cpp test/robot_multibody_test.cpp
    LIBS tiago::sim_physics
    LABELS "unit;simulator" TIMEOUT 120)
  target_compile_definitions(simulator_physics_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  tiago_add_gtest(simulator_unit_tests
    SOURCES test/sensors_test.cpp test/simulation_test.cpp test/kinematic_robot_test.cpp test/contact_test.cpp
            test/world_test.cpp
    LIBS tiago::sim_core
    LABELS "unit;simulator" TIMEOUT 60)
  target_compile_definitions(simulator_unit_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# tiago::sim_node — the DDS adapter, and the tiago_sim executable.
add_library(tiago_sim_node STATIC sim_node.cpp)
add_library(tiago::sim_node ALIAS tiago_sim_node)
target_link_libraries(tiago_sim_node PUBLIC tiago::sim_core tiago::dds)
tiago_warnings(tiago_sim_node)

add_executable(tiago_sim main.cpp)
target_link_libraries(tiago_sim PRIVATE tiago::sim_node)
tiago_warnings(tiago_sim)
