# tiago::common — config, logging, clock, shutdown, request book-keeping, text.
# Knows nothing of DDS.
add_library(tiago_common STATIC
  config.cpp
  logging.cpp
  main.cpp
  request_tracker.cpp
  shutdown.cpp
  text.cpp)
add_library(tiago::common ALIAS tiago_common)
target_include_directories(tiago_common PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(tiago_common PUBLIC yaml-cpp spdlog::spdlog fmt::fmt CLI11::CLI11 Threads::Threads)
target_compile_features(tiago_common PUBLIC cxx_std_20)
tiago_warnings(tiago_common)

# tiago::dds — the typed DDS layer over Fast DDS.
add_library(tiago_dds STATIC
  dds/action.cpp
  dds/conversions.cpp
  dds/lockstep.cpp
  dds/node.cpp
  dds/pose_source.cpp
  dds/qos.cpp
  dds/sim_clock.cpp)
add_library(tiago::dds ALIAS tiago_dds)
target_link_libraries(tiago_dds PUBLIC tiago::common tiago::robot tiago::msgs fastrtps fastcdr Eigen3::Eigen)
target_compile_definitions(tiago_dds PRIVATE
  TIAGO_DDS_PROFILES_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/deploy/dds")
tiago_warnings(tiago_dds)

# tiago::robot — the robot description and its forward kinematics.
add_library(tiago_robot STATIC
  robot/kinematics.cpp
  robot/pose_filter.cpp
  robot/robot_description.cpp)
add_library(tiago::robot ALIAS tiago_robot)
target_link_libraries(tiago_robot PUBLIC tiago::common Eigen3::Eigen)
target_compile_definitions(tiago_robot PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tiago_warnings(tiago_robot)

# tiago::places — the room's surfaces a deployment names (deploy/places).
add_library(tiago_places STATIC places/places.cpp)
add_library(tiago::places ALIAS tiago_places)
target_link_libraries(tiago_places PUBLIC tiago::common Eigen3::Eigen)
target_compile_definitions(tiago_places PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
tiago_warnings(tiago_places)

add_subdirectory(topic)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(common_unit_tests
    SOURCES test/config_test.cpp test/request_tracker_test.cpp test/clock_test.cpp test/text_test.cpp
    LIBS tiago::common
    LABELS "unit;common" TIMEOUT 30)
  tiago_add_gtest(robot_unit_tests
    SOURCES robot/test/kinematics_test.cpp robot/test/pose_filter_test.cpp
    LIBS tiago::robot
    LABELS "unit;common;simulator" TIMEOUT 30)
  tiago_add_gtest(places_unit_tests
    SOURCES places/test/places_test.cpp
    LIBS tiago::places
    LABELS "unit;common" TIMEOUT 30)
  tiago_add_gtest(dds_unit_tests
    SOURCES dds/test/qos_test.cpp dds/test/action_test.cpp dds/test/lockstep_test.cpp dds/test/stamped_history_test.cpp
    LIBS tiago::dds tiago::test_support
    LABELS "unit;common" TIMEOUT 60)
endif()
