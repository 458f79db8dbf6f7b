# tiago::common — config, logging, clock, shutdown, request book-keeping, text.
# Knows nothing of DDS.
tiago_library(tiago_common ALIAS common
  SOURCES config.cpp logging.cpp main.cpp request_tracker.cpp shutdown.cpp text.cpp
  PUBLIC yaml-cpp spdlog::spdlog fmt::fmt CLI11::CLI11 Threads::Threads)

# tiago::dds — the typed DDS layer over Fast DDS.
tiago_library(tiago_dds ALIAS dds
  SOURCES dds/action.cpp dds/conversions.cpp dds/lockstep.cpp dds/node.cpp dds/pose_source.cpp dds/qos.cpp
          dds/sim_clock.cpp
  PUBLIC tiago::common tiago::robot tiago::msgs fastrtps fastcdr Eigen3::Eigen)
target_compile_definitions(tiago_dds PRIVATE
  TIAGO_DDS_PROFILES_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/deploy/dds")

# tiago::robot — the robot description and its forward kinematics.
tiago_library(tiago_robot ALIAS robot
  SOURCES robot/kinematics.cpp robot/pose_filter.cpp robot/robot_description.cpp
  PUBLIC tiago::common Eigen3::Eigen
  SOURCE_DIR)

# tiago::places — the room's surfaces a deployment names (deploy/places).
tiago_library(tiago_places ALIAS places SOURCES places/places.cpp PUBLIC tiago::common Eigen3::Eigen SOURCE_DIR)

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
