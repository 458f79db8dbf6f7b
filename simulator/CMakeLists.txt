# tiago::sim_world — world file, ray casting and the ray-cast sensors. Pure
# geometry on Eigen: no Simbody, no DDS.
add_library(tiago_sim_world STATIC
  kinematic_robot.cpp
  raycast.cpp
  sensors.cpp
  simulation.cpp
  world.cpp)
add_library(tiago::sim_world ALIAS tiago_sim_world)
target_link_libraries(tiago_sim_world PUBLIC tiago::common tiago::robot Eigen3::Eigen)
target_compile_definitions(tiago_sim_world PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tiago_warnings(tiago_sim_world)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(simulator_unit_tests
    SOURCES test/sensors_test.cpp test/simulation_test.cpp
    LIBS tiago::sim_world
    LABELS "unit;simulator" TIMEOUT 60)
  target_compile_definitions(simulator_unit_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# tiago::sim_node — the DDS adapter, and the tiago_sim executable.
add_library(tiago_sim_node STATIC sim_node.cpp)
add_library(tiago::sim_node ALIAS tiago_sim_node)
target_link_libraries(tiago_sim_node PUBLIC tiago::sim_world tiago::dds)
tiago_warnings(tiago_sim_node)

add_executable(tiago_sim main.cpp)
target_link_libraries(tiago_sim PRIVATE tiago::sim_node)
tiago_warnings(tiago_sim)
