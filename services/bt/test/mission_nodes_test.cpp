// Mission nodes against real DDS peers (shared memory, in this process): a
// tree that halts a Navigate node cancels its request; MapKnown tells a
// saved map from a fresh one.
#include "services/bt/mission_nodes.hpp"

#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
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

}  // namespace
}  // namespace tiago::bt
