# tiago::perception — colour segmentation, 3D placement from depth, and
# the tracks that fuse repeated sightings. No DDS.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
add_library(tiago_perception_lib STATIC
  colour_segmentation.cpp
  height_map.cpp
  object_locator.cpp
  perception_config.cpp
  robot_body.cpp
  snapshot.cpp
  tracker.cpp)
add_library(tiago::perception ALIAS tiago_perception_lib)
target_link_libraries(tiago_perception_lib PUBLIC tiago::common tiago::robot Eigen3::Eigen PRIVATE ${OpenCV_LIBS})
target_include_directories(tiago_perception_lib SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(tiago_perception_lib PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tiago_warnings(tiago_perception_lib)

if(TIAGO_BUILD_TESTS)
  # On images that the simulator's camera renders (the simulator library
  # in-process: the test knows the truth, the code under test does not).
  tiago_add_gtest(perception_unit_tests
    SOURCES test/perception_test.cpp test/height_map_test.cpp
    LIBS tiago::perception tiago::sim_core
    LABELS "unit;perception" TIMEOUT 120)
  target_compile_definitions(perception_unit_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# tiago::perception_node — the DDS adapter, and the tiago_perception executable.
add_library(tiago_perception_node STATIC perception_node.cpp)
add_library(tiago::perception_node ALIAS tiago_perception_node)
target_link_libraries(tiago_perception_node PUBLIC tiago::perception tiago::dds tiago::robot)
tiago_warnings(tiago_perception_node)

add_executable(tiago_perception main.cpp)
target_link_libraries(tiago_perception PRIVATE tiago::perception_node)
tiago_warnings(tiago_perception)
