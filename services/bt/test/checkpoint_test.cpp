// tiago_bt's checkpoint: written as JSON and read back, and what a tree
// started again on it does: it skips the jars already carried, keeps the
// jar in the hand, and after a restart in the middle of a grasp asks the
// fingers (real DDS over shared memory) whether the jar is held.
#include "services/bt/checkpoint.hpp"

#include "common/config.hpp"
#include "services/bt/mission_nodes.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <thread>

namespace tiago::bt {
namespace {

using namespace std::chrono_literals;

Checkpoint some_progress() {
  Checkpoint c;
  c.carried = {"honey", "jam_purple"};
  c.given_up = {"jam_blue"};
  c.placed = {{-0.25, -0.63}, {-0.45, -0.63}};
  c.held = Checkpoint::Jar{"jam_red", {1.7, -0.3, 0.89}, std::array{1.1, -0.3, 0.0}};
  c.grasping = Checkpoint::Jar{"jam_red", {1.7, -0.3, 0.89}, std::nullopt};
  return c;
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".json");
}

TEST(Checkpoint, IsReadBackAsItWasWritten) {
  const auto file = temp_file("checkpoint");
  std::filesystem::remove(file);
  EXPECT_FALSE(load_checkpoint(file)) << "no file: nothing to resume";
  save_checkpoint(file, some_progress());
  const auto back = load_checkpoint(file);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, some_progress());
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  EXPECT_EQ(describe(*back),
            "carried honey, jam_purple; gave up jam_blue; 2 spot(s) used; jam_red in the hand; "
            "a grasp of jam_red under way");
  std::filesystem::remove(file);
}

TEST(Checkpoint, AFileThatIsNotOneIsAnErrorNamingIt) {
  const auto file = temp_file("not_a_checkpoint");
  for (const std::string text : {"{", R"({"carried": ["honey"]})", R"({"carried": [], "given_up": [], "placed": [],
      "held": {"label": "honey", "base": [1, 2], "robot": null}})"}) {
    std::ofstream(file) << text;
    try {
      load_checkpoint(file);
      ADD_FAILURE() << "accepted " << text;
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.file(), file.string());
      EXPECT_NE(std::string(e.what()).find("not a tiago_bt checkpoint"), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove(file);
}

/// Ticks `xml` on `context` at simulated time `t` until it ends.
Status run(MissionContext& context, const std::string& xml, double t = 2.0) {
  Factory factory;
  register_mission_nodes(factory, context);
  TreeOptions options;
  options.clock = [t] { return t; };
  context.now = std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(t));
  auto tree = factory.load_text(R"(<root BTCPP_format="4"><BehaviorTree ID="T">)" + xml + "</BehaviorTree></root>",
                                options);
  Status s = Status::kRunning;
  for (int i = 0; i < 10 && s == Status::kRunning; ++i) s = tree.tick_once();
  return s;
}

TEST(Checkpoint, AResumedTreeSkipsTheJarsCarriedAndKeepsTheJarInTheHand) {
  MissionContext before;
  before.targets.carried("honey");
  before.placed.emplace_back(-0.25, -0.63);
  before.held = MissionContext::Held{"jam_red", {1.7, -0.3, 0.89}, robot::PlanarPose{1.1, -0.3, 0.1}};
  const auto saved = checkpoint_of(before);

  MissionContext after;
  resume(after, saved);
  EXPECT_EQ(checkpoint_of(after), saved);
  EXPECT_EQ(run(after, R"(<Sequence><TargetIsCarried target="honey"/><Holding label="jam_red"/></Sequence>)"),
            Status::kSuccess);
  EXPECT_EQ(run(after, R"(<TargetIsCarried target="jam_red"/>)"), Status::kFailure);
  ASSERT_EQ(after.placed.size(), 1u);
  EXPECT_DOUBLE_EQ(after.placed[0].x(), -0.25);
}

/// Whether a tree resumed in the middle of a grasp of jam_red finds it in
/// the hand, with the fingers squeezing `force` N each.
Status holding_after_a_restart_mid_grasp(int domain, double force) {
  dds::Node sim("sim_stand_in", dds::NodeOptions{"shm", domain});
  auto pub = sim.publisher<tiago_msgs::msg::GripperState>("gripper/state", dds::Qos::reliable(5));
  dds::Node node("bt_test", dds::NodeOptions{"shm", domain});
  dds::History<tiago_msgs::msg::GripperState> gripper(node, "gripper/state", dds::Qos::reliable(5), 4);
  EXPECT_TRUE(pub->wait_for_subscribers(1, 5s));
  tiago_msgs::msg::GripperState g;
  g.header().stamp().sec(1);
  g.left_force(force);
  g.right_force(force);
  pub->publish(g);
  EXPECT_TRUE(pub->wait_for_acknowledgments(5s));
  MissionContext context;
  context.gripper = &gripper;
  Checkpoint saved;
  saved.grasping = Checkpoint::Jar{"jam_red", {1.7, -0.3, 0.89}, std::nullopt};
  resume(context, saved);
  return run(context, R"(<Holding label="jam_red"/>)");
}

TEST(Checkpoint, AfterARestartMidGraspTheFingersTellWhetherTheJarIsHeld) {
  EXPECT_EQ(holding_after_a_restart_mid_grasp(test::test_domain(89), 12.0), Status::kSuccess);
  EXPECT_EQ(holding_after_a_restart_mid_grasp(test::test_domain(89), 0.0), Status::kFailure);
}

}  // namespace
}  // namespace tiago::bt
