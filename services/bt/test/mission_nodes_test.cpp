// Mission nodes against real DDS peers (shared memory, in this process): a
// tree that halts a Navigate node cancels its request; MapKnown tells a
// saved map from a fresh one; a gripped jar is put back where it was.
#include "services/bt/mission_nodes.hpp"

#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

namespace tiago::bt {
namespace {

using namespace std::chrono_literals;

TEST(MissionNodes, ATimeoutThatHaltsNavigateCancelsItsRequest) {
  const int domain = test::test_domain(84);
  dds::Node server_node("navigation_stand_in", dds::NodeOptions{"shm", domain});
  std::atomic<int> goals{0}, cancels{0};
  // A navigation that takes every goal and never finishes one.
  dds::NavigateServer server(
      server_node, "navigate", [&](dds::NavigateServer&, const auto&) { ++goals; },
      [&](dds::NavigateServer&, const auto&) { ++cancels; });
  dds::Node node("bt_test", dds::NodeOptions{"shm", domain});
  SteadyClock clock;
  dds::NavigateClient client(node, "navigate", clock);
  ASSERT_TRUE(test::eventually([&] { return client.servers() > 0; }, 5s));
  MissionContext context;
  context.navigate = &client;
  Factory factory;
  register_mission_nodes(factory, context);
  TreeOptions options;
  const auto start = std::chrono::steady_clock::now();
  options.clock = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  auto tree = factory.load_text(R"(<root BTCPP_format="4">
  <BehaviorTree ID="T">
    <Timeout msec="300"><Navigate goal="1.0;2.0"/></Timeout>
  </BehaviorTree>
</root>)",
                                options);
  Status s = Status::kRunning;
  for (int i = 0; i < 200 && s == Status::kRunning; ++i) {
    s = tree.tick_once();
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(s, Status::kFailure) << "the timeout fails the tree";
  EXPECT_GE(goals.load(), 1) << "the goal reached the server";
  EXPECT_TRUE(test::eventually([&] { return cancels.load() == 1; }, 2s)) << "the halted request was cancelled";
}

/// A map `known` of whose cells are free or occupied, the rest unknown.
nav_msgs::msg::OccupancyGrid map_with(double known) {
  nav_msgs::msg::OccupancyGrid map;
  map.info().width(200);
  map.info().height(100);
  map.info().resolution(0.025f);
  map.data().assign(200 * 100, static_cast<char>(-1));
  std::fill_n(map.data().begin(), static_cast<std::size_t>(known * 200 * 100), 0);
  return map;
}

TEST(MissionNodes, KnownFractionCountsFreeAndOccupiedCells) {
  EXPECT_DOUBLE_EQ(known_fraction(map_with(0.0)), 0.0);
  EXPECT_DOUBLE_EQ(known_fraction(map_with(0.25)), 0.25);
  auto map = map_with(0.5);
  map.data()[0] = 100;  // occupied is known too
  EXPECT_DOUBLE_EQ(known_fraction(map), 0.5);
  EXPECT_DOUBLE_EQ(known_fraction(nav_msgs::msg::OccupancyGrid{}), 0.0);
}

/// Runs `<MapKnown/>` against whatever `map` the domain has; its outcome.
Status map_known_on(int domain) {
  dds::Node node("bt_test", dds::NodeOptions{"shm", domain});
  dds::History<nav_msgs::msg::OccupancyGrid> map(node, "map", dds::Qos::latched(), 4);
  MissionContext context;
  context.map = &map;
  Factory factory;
  register_mission_nodes(factory, context);
  TreeOptions options;
  double t = 0;
  options.clock = [&] { return t; };
  auto tree = factory.load_text(
      R"(<root BTCPP_format="4"><BehaviorTree ID="T"><MapKnown min_known="0.8" wait="2"/></BehaviorTree></root>)",
      options);
  Status s = Status::kRunning;
  // Simulated time goes as fast as wall time: the map has 2 s to arrive.
  for (; s == Status::kRunning && t <= 3; t += 0.02) {
    context.now = std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(t));
    s = tree.tick_once();
    std::this_thread::sleep_for(20ms);
  }
  return s;
}

TEST(MissionNodes, MapKnownSucceedsOnASavedMapAndFailsOnAFreshOneOrNone) {
  const int domain = test::test_domain(85);
  EXPECT_EQ(map_known_on(domain), Status::kFailure) << "no map within the wait";
  dds::Node mapping("mapping_stand_in", dds::NodeOptions{"shm", domain});
  auto pub = mapping.publisher<nav_msgs::msg::OccupancyGrid>("map", dds::Qos::latched());
  ASSERT_TRUE(pub->publish(map_with(0.9)));
  EXPECT_EQ(map_known_on(domain), Status::kSuccess) << "90 % known: a saved map";
  ASSERT_TRUE(pub->publish(map_with(0.4)));
  EXPECT_EQ(map_known_on(domain), Status::kFailure) << "40 % known: the first scans";
}

/// A manipulation service that does every request at once, and what it was asked.
struct ManipulationStandIn {
  explicit ManipulationStandIn(int domain)
      : node("manipulation_stand_in", dds::NodeOptions{"shm", domain}),
        server(node, "manipulate", [this](dds::ManipulateServer& s, const tiago_msgs::msg::ManipulateGoal& g) {
          {
            std::lock_guard lock(mutex);
            goals.push_back(g);
          }
          tiago_msgs::msg::ManipulateResult r;
          r.goal_id(g.goal_id());
          r.error_code(tiago_msgs::msg::ErrorCode_Constants::OK);
          s.send_result(r);
        }) {}
  std::vector<tiago_msgs::msg::ManipulateGoal> asked() {
    std::lock_guard lock(mutex);
    return goals;
  }
  dds::Node node;
  dds::ManipulateServer server;
  std::mutex mutex;
  std::vector<tiago_msgs::msg::ManipulateGoal> goals;
};

/// Ticks `xml` (a tree beside the shipped ones, so that it can include
/// carry.xml) every 10 ms of a manual clock until it ends.
Status run_tree(MissionContext& context, ManualClock& clock, const std::string& xml) {
  Factory factory;
  register_mission_nodes(factory, context);
  TreeOptions options;
  options.clock = [&] { return to_seconds(clock.now()); };
  auto tree = factory.load_text(xml, options, TIAGO_SOURCE_DIR "/services/bt/trees/test.xml");
  Status s = Status::kRunning;
  for (int i = 0; i < 500 && s == Status::kRunning; ++i) {
    clock.advance(10ms);
    context.now = clock.now();
    s = tree.tick_once();
    std::this_thread::sleep_for(5ms);
  }
  return s;
}

// Seed 32 of level 3: a chair pushed behind the robot blocked the back-up
// after a grasp; the tree put the carry off with the jar in the hand, and
// the next grasp opened the hand over another jar.
TEST(MissionNodes, AJarInTheHandIsPutBackWhereItStoodAndTheHandIsThenFree) {
  const int domain = test::test_domain(86);
  ManipulationStandIn manipulation(domain);
  dds::Node node("bt_test", dds::NodeOptions{"shm", domain});
  ManualClock clock;
  dds::ManipulateClient client(node, "manipulate", clock);
  ASSERT_TRUE(test::eventually([&] { return client.servers() > 0; }, 5s));
  MissionContext context;
  context.manipulate = &client;
  EXPECT_EQ(run_tree(context, clock, R"(<root BTCPP_format="4" main_tree_to_execute="T">
  <BehaviorTree ID="T"><PutBack/></BehaviorTree>
</root>)"),
            Status::kFailure)
      << "nothing to put back";
  EXPECT_TRUE(manipulation.asked().empty());
  EXPECT_EQ(run_tree(context, clock, R"(<root BTCPP_format="4" main_tree_to_execute="T">
  <include path="carry.xml"/>
  <BehaviorTree ID="T">
    <Sequence>
      <Grasp target="1.5;-0.2;0.9575" label="honey"/>
      <Holding/>
      <Holding label="honey"/>
      <Inverter><Holding label="jam_red"/></Inverter>
      <SubTree ID="EmptyTheHand" label="jam_red"/>
      <PutBack/>
      <Inverter><Holding/></Inverter>
      <SubTree ID="EmptyTheHand" label="honey"/>
    </Sequence>
  </BehaviorTree>
</root>)"),
            Status::kSuccess);
  const auto asked = manipulation.asked();
  ASSERT_EQ(asked.size(), 2u) << "a grasp and one place: a hand free of that jar is left as it is";
  EXPECT_EQ(asked[1].action(), tiago_msgs::msg::ManipulateGoal_Constants::PLACE);
  EXPECT_DOUBLE_EQ(asked[1].target().x(), 1.5);
  EXPECT_DOUBLE_EQ(asked[1].target().y(), -0.2);
  EXPECT_NEAR(asked[1].target().z(), 0.9575 - context.jar_height / 2, 1e-12) << "the base where it stood";
}

TEST(MissionNodes, TheGripStandIsDrivenBackToOnlyAlongTheLineOfTheBackUp) {
  const robot::PlanarPose gripped{1.0, -0.9, 0.8};
  const GripStandSlack slack;
  const Eigen::Vector2d heading(std::cos(gripped.yaw), std::sin(gripped.yaw));
  const auto backed = [&](double d, double sideways, double turned) {
    return robot::PlanarPose{gripped.x - d * heading.x() - sideways * heading.y(),
                             gripped.y - d * heading.y() + sideways * heading.x(), gripped.yaw + turned};
  };
  EXPECT_NEAR(grip_stand(backed(0.06, 0, 0), gripped, slack).value(), 0.06, 1e-12);
  EXPECT_NEAR(grip_stand(backed(0.0, 0, 0), gripped, slack).value(), 0.0, 1e-12);
  EXPECT_NEAR(grip_stand(backed(-0.02, 0.01, 0.05), gripped, slack).value(), -0.02, 1e-3) << "rolled on a little";
  EXPECT_FALSE(grip_stand(backed(0.06, 0.05, 0), gripped, slack)) << "pushed sideways";
  EXPECT_FALSE(grip_stand(backed(0.06, 0, 0.2), gripped, slack)) << "turned";
  EXPECT_FALSE(grip_stand(backed(0.5, 0, 0), gripped, slack)) << "driven away";
  EXPECT_FALSE(grip_stand(backed(0.06, 0, 2 * M_PI - 0.2), gripped, slack)) << "turned, the other way round";
  EXPECT_TRUE(grip_stand(backed(0.06, 0, 2 * M_PI), gripped, slack)) << "a whole turn is no turn";
}

}  // namespace
}  // namespace tiago::bt
