// A mission node's request against a real navigate server (DDS over shared
// memory, in this process): a tree that halts the node cancels the request.
#include "services/bt/mission_nodes.hpp"

#include "tests/support/process.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace tiago::bt
