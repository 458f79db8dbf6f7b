// The mission trees shipped in services/bt/trees load with the mission's
// nodes: every node type known, every port given, every SubTree found.
#include "services/bt/mission_nodes.hpp"
#include "services/bt/target_tally.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <regex>
#include <sstream>

namespace tiago::bt {
namespace {

TEST(MissionTrees, TheShippedTreesLoadWithTheMissionNodes) {
  MissionContext context;  // nothing is ticked: no service is needed
  Factory factory;
  register_mission_nodes(factory, context);
  TreeOptions options;
  options.clock = [] { return 0.0; };
  for (const char* file : {"one_jar.xml", "three_jars.xml"}) {
    SCOPED_TRACE(file);
    const auto tree = factory.load_file(std::string(TIAGO_SOURCE_DIR "/services/bt/trees/") + file, options);
    int grasps = 0;
    tree.visit([&](const Node& n, int) { grasps += n.type() == "Grasp"; });
    const bool one = std::string(file) == "one_jar.xml";
    EXPECT_EQ(grasps, one ? 1 : 6) << "one grasp per jar, in each of three_jars' two passes";
    EXPECT_EQ(count_targets(tree), one ? 1u : 3u);
  }
}

// The grasp's plan checks the lifted jar along a back-up of
// TaskConfig::back_up (and lifts it higher when that would touch): the
// tree's back-up after a grasp must be that one.
TEST(MissionTrees, TheBackUpAfterAGraspIsTheOneTheGraspIsPlannedFor) {
  MissionContext context;
  Factory factory;
  register_mission_nodes(factory, context);
  TreeOptions options;
  options.clock = [] { return 0.0; };
  const auto tree = factory.load_file(TIAGO_SOURCE_DIR "/services/bt/trees/three_jars.xml", options);
  // tiago_manipulation reads the deployment's file; tiago_bt's choices use the defaults.
  const double shipped = YAML::LoadFile(TIAGO_SOURCE_DIR "/deploy/config/manipulation.yaml")["back_up"].as<double>();
  EXPECT_DOUBLE_EQ(shipped, manipulation::TaskConfig{}.back_up) << "deploy/config/manipulation.yaml";
  int back_ups = 0;
  tree.visit([&](const Node& n, int) {
    if (n.type() != "DriveStraight" || n.name() != "back up") return;
    ++back_ups;
    EXPECT_DOUBLE_EQ(n.get_input<double>("distance"), -manipulation::TaskConfig{}.back_up) << "line " << n.line();
  });
  EXPECT_GT(back_ups, 0);
}

TEST(MissionTrees, TheTreesHoldNoCoordinatesOfTheRoom) {
  // A position is "x;y" or "x;y;z" in a port; the trees must find them all.
  const std::regex position(R"(="\s*-?[0-9.]+\s*;\s*-?[0-9.]+)");
  for (const char* file : {"one_jar.xml", "three_jars.xml", "carry.xml"}) {
    SCOPED_TRACE(file);
    std::ifstream in(std::string(TIAGO_SOURCE_DIR "/services/bt/trees/") + file);
    ASSERT_TRUE(in);
    std::stringstream text;
    text << in.rdbuf();
    std::smatch m;
    const std::string xml = text.str();
    EXPECT_FALSE(std::regex_search(xml, m, position)) << "a coordinate: " << m.str();
  }
}

TEST(MissionTrees, ATreeWithAWrongPortIsRejectedWithItsLine) {
  MissionContext context;
  Factory factory;
  register_mission_nodes(factory, context);
  const std::string xml = R"(<root BTCPP_format="4">
  <BehaviorTree ID="T">
    <Navigate gaol="1;2"/>
  </BehaviorTree>
</root>)";
  try {
    factory.load_text(xml, {}, "bad.xml");
    FAIL() << "loaded";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_NE(std::string(e.what()).find("gaol"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tiago::bt
