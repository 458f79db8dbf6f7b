# tiago::perception — colour segmentation, 3D placement from depth, and
# the tracks that fuse repeated sightings. No DDS.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
tiago_library(tiago_perception_lib ALIAS perception
  SOURCES colour_segmentation.cpp height_map.cpp object_locator.cpp perception_config.cpp robot_body.cpp
          snapshot.cpp tracker.cpp
  PUBLIC tiago::common tiago::robot Eigen3::Eigen
  PRIVATE ${OpenCV_LIBS}
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS}
  SOURCE_DIR)

if(TIAGO_BUILD_TESTS)
  # On images that the simulator's camera renders (the simulator library
  # in-process: the test knows the truth, the code under test does not).
  tiago_add_gtest(perception_unit_tests
    SOURCES test/perception_test.cpp test/height_map_test.cpp
    LIBS tiago::perception tiago::sim_core
    LABELS "unit;perception" TIMEOUT 120 SOURCE_DIR)
endif()

# tiago::perception_node — the DDS adapter, and the tiago_perception executable.
tiago_service(perception SOURCES perception_node.cpp LIBS tiago::perception tiago::dds tiago::robot)
