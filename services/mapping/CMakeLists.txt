# tiago::mapping — occupancy grid, configuration space, map files. No DDS.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
add_library(tiago_mapping_lib STATIC
  cspace.cpp
  map_io.cpp
  mapping_config.cpp
  occupancy_mapper.cpp)
add_library(tiago::mapping ALIAS tiago_mapping_lib)
target_link_libraries(tiago_mapping_lib PUBLIC tiago::common Eigen3::Eigen PRIVATE ${OpenCV_LIBS})
target_include_directories(tiago_mapping_lib SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
tiago_warnings(tiago_mapping_lib)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(mapping_unit_tests
    SOURCES test/occupancy_mapper_test.cpp test/cspace_test.cpp test/map_io_test.cpp test/mapping_config_test.cpp
    LIBS tiago::mapping
    LABELS "unit;mapping" TIMEOUT 60)
endif()

# tiago::mapping_node — the DDS adapter, and the tiago_mapping executable.
add_library(tiago_mapping_node STATIC mapping_node.cpp)
add_library(tiago::mapping_node ALIAS tiago_mapping_node)
target_link_libraries(tiago_mapping_node PUBLIC tiago::mapping tiago::dds tiago::robot tiago::places)
tiago_warnings(tiago_mapping_node)

add_executable(tiago_mapping main.cpp)
target_link_libraries(tiago_mapping PRIVATE tiago::mapping_node)
tiago_warnings(tiago_mapping)
