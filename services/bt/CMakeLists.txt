# tiago::bt — the behaviour-tree engine: tick-based nodes, a typed
# blackboard, trees loaded from BehaviorTree.CPP v4 XML. No DDS.
find_package(tinyxml2 REQUIRED)
tiago_library(tiago_bt_lib ALIAS bt
  SOURCES blackboard.cpp control_nodes.cpp decorator_nodes.cpp factory.cpp node.cpp ports.cpp target_tally.cpp
          tree.cpp
  PRIVATE tinyxml2::tinyxml2)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(bt_unit_tests
    SOURCES
      test/blackboard_test.cpp
      test/control_nodes_test.cpp
      test/decorator_nodes_test.cpp
      test/factory_test.cpp
      test/node_test.cpp
      test/ports_test.cpp
      test/target_tally_test.cpp
      test/tree_test.cpp
    LIBS tiago::bt
    LABELS "unit;bt" TIMEOUT 60)
endif()

# tiago::bt_choices — where to explore, stand and place, on the grids and
# the places file. No DDS.
tiago_library(tiago_bt_choices ALIAS bt_choices
  SOURCES frontiers.cpp place_spots.cpp scene_objects.cpp sight.cpp stand_points.cpp
  PUBLIC tiago::places Eigen3::Eigen fmt::fmt)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(bt_choices_tests
    SOURCES test/frontiers_test.cpp test/stand_points_test.cpp test/place_spots_test.cpp test/sight_test.cpp
            test/scene_objects_test.cpp
    LIBS tiago::bt_choices
    LABELS "unit;bt" TIMEOUT 60)
endif()

# tiago::bt_mission — the mission's action nodes over DDS, and tiago_bt.
find_package(nlohmann_json 3 REQUIRED)
tiago_library(tiago_bt_mission ALIAS bt_mission
  SOURCES mission_nodes.cpp choice_nodes.cpp checkpoint.cpp
  PUBLIC tiago::bt tiago::bt_choices tiago::dds tiago::manipulation tiago::places
  PRIVATE nlohmann_json::nlohmann_json)
tiago_executable(tiago_bt SOURCES main.cpp LIBS tiago::bt_mission)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(bt_mission_tests
    SOURCES test/mission_trees_test.cpp test/mission_nodes_test.cpp test/checkpoint_test.cpp
    LIBS tiago::bt_mission tiago::test_support yaml-cpp
    LABELS "unit;bt" TIMEOUT 30 SOURCE_DIR)
endif()
