# tiago::bt — the behaviour-tree engine: tick-based nodes, a typed
# blackboard, trees loaded from BehaviorTree.CPP v4 XML. No DDS.
find_package(tinyxml2 REQUIRED)
add_library(tiago_bt_lib STATIC
  blackboard.cpp
  control_nodes.cpp
  decorator_nodes.cpp
  factory.cpp
  node.cpp
  ports.cpp
  target_tally.cpp
  tree.cpp)
add_library(tiago::bt ALIAS tiago_bt_lib)
target_include_directories(tiago_bt_lib PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_compile_features(tiago_bt_lib PUBLIC cxx_std_20)
target_link_libraries(tiago_bt_lib PRIVATE tinyxml2::tinyxml2)
tiago_warnings(tiago_bt_lib)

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
add_library(tiago_bt_choices STATIC
  frontiers.cpp
  place_spots.cpp
  scene_objects.cpp
  sight.cpp
  stand_points.cpp)
add_library(tiago::bt_choices ALIAS tiago_bt_choices)
target_include_directories(tiago_bt_choices PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(tiago_bt_choices PUBLIC tiago::places Eigen3::Eigen fmt::fmt)
tiago_warnings(tiago_bt_choices)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(bt_choices_tests
    SOURCES test/frontiers_test.cpp test/stand_points_test.cpp test/place_spots_test.cpp test/sight_test.cpp
            test/scene_objects_test.cpp
    LIBS tiago::bt_choices
    LABELS "unit;bt" TIMEOUT 60)
endif()

# tiago::bt_mission — the mission's action nodes over DDS, and tiago_bt.
add_library(tiago_bt_mission STATIC mission_nodes.cpp choice_nodes.cpp)
add_library(tiago::bt_mission ALIAS tiago_bt_mission)
target_link_libraries(tiago_bt_mission PUBLIC tiago::bt tiago::bt_choices tiago::dds tiago::manipulation tiago::places)
tiago_warnings(tiago_bt_mission)

add_executable(tiago_bt main.cpp)
target_link_libraries(tiago_bt PRIVATE tiago::bt_mission)
tiago_warnings(tiago_bt)

if(TIAGO_BUILD_TESTS)
  tiago_add_gtest(bt_mission_tests
    SOURCES test/mission_trees_test.cpp test/mission_nodes_test.cpp
    LIBS tiago::bt_mission tiago::test_support yaml-cpp
    LABELS "unit;bt" TIMEOUT 30)
  target_compile_definitions(bt_mission_tests PRIVATE TIAGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
