# tiago::mapping — occupancy grid, configuration space, map files. No DDS.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
tiago_library(tiago_mapping_lib ALIAS mapping
  SOURCES cspace.cpp map_io.cpp mapping_config.cpp occupancy_mapper.cpp
  PUBLIC tiago::common Eigen3::Eigen
  PRIVATE ${OpenCV_LIBS}
  SYSTEM_INCLUDES ${OpenCV_INCLUDE_DIRS})

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(mapping_unit_tests
    SOURCES test/occupancy_mapper_test.cpp test/cspace_test.cpp test/map_io_test.cpp test/mapping_config_test.cpp
    LIBS tiago::mapping
    LABELS "unit;mapping" TIMEOUT 60)
endif()

# tiago::mapping_node — the DDS adapter, and the tiago_mapping executable.
tiago_service(mapping SOURCES mapping_node.cpp LIBS tiago::mapping tiago::dds tiago::robot tiago::places)
