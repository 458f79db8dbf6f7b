// The request pattern over real DDS participants in one process (shared
// memory), with a ManualClock for the client's timeouts.
#include "common/dds/action.hpp"
#include "common/dds/sim_clock.hpp"

#include "tests/support/process.hpp"

#include <gtest/gtest.h>

namespace tiago::dds {
namespace {

using namespace std::chrono_literals;
using tiago_msgs::msg::PlanGoal;
using tiago_msgs::msg::PlanResult;

/// Each test its own DDS domain, so tests may run in parallel.
NodeOptions test_domain(int offset) { return NodeOptions{"shm", test::test_domain(offset)}; }

using test::eventually;

TEST(ActionClient, GoalWithoutServerTimesOutOnTheClientsClock) {
  Node node("client", test_domain(1));
  ManualClock clock;
  PlanClient client(node, "plan", clock);
  auto id = client.send(PlanGoal{}, 2s);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(client.state(id), GoalState::kWaitingForServer) << "wall time must not time it out";
  clock.advance(1999ms);
  EXPECT_EQ(client.state(id), GoalState::kWaitingForServer);
  clock.advance(1ms);
  EXPECT_EQ(client.state(id), GoalState::kTimedOut);
  auto r = client.result(id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->error_code(), ErrorCode::TIMEOUT);
  EXPECT_NE(r->message().find("no server for 'plan'"), std::string::npos) << r->message();
}

TEST(ActionClient, RoundTripWithFeedbackAndResult) {
  Node server_node("server", test_domain(2));
  Node client_node("client", test_domain(2));
  PlanServer server(server_node, "plan", [](PlanServer& server, const PlanGoal& g) {
    tiago_msgs::msg::PlanFeedback f;
    f.goal_id() = g.goal_id();
    f.stage("searching");
    server.publish_feedback(f);
    PlanResult r;
    r.goal_id() = g.goal_id();
    r.error_code(ErrorCode::OK);
    r.message("planned with " + g.planner());
    r.length(g.goal().x() - g.start().x());
    server.send_result(r);
  });
  SteadyClock clock;
  PlanClient client(client_node, "plan", clock);
  PlanGoal goal;
  goal.planner("astar");
  goal.goal().x(3.0);
  auto r = client.call(goal, 5s);
  EXPECT_EQ(r.error_code(), ErrorCode::OK) << r.message();
  EXPECT_EQ(r.message(), "planned with astar");
  EXPECT_DOUBLE_EQ(r.length(), 3.0);
  EXPECT_EQ(r.goal_id().client(), client.client_name());
}

TEST(ActionClient, CancelReachesTheServerAndEndsTheGoal) {
  Node server_node("server", test_domain(3));
  Node client_node("client", test_domain(3));
  std::mutex m;
  std::optional<GoalId> active;
  PlanServer server(
      server_node, "plan",
      [&](PlanServer&, const PlanGoal& g) {
        std::lock_guard lock(m);
        active = g.goal_id();  // keeps running until cancelled
      },
      [](PlanServer& server, const GoalId& id) {
        PlanResult r;
        r.goal_id() = id;
        r.error_code(ErrorCode::CANCELLED);
        r.message("cancelled");
        server.send_result(r);
      });
  SteadyClock clock;
  PlanClient client(client_node, "plan", clock);
  auto id = client.send(PlanGoal{}, 10s);
  ASSERT_TRUE(eventually([&] {
    client.state(id);  // may publish the goal: the server's callback takes m
    std::lock_guard lock(m);
    return active.has_value();
  }, 5s));
  client.cancel(id);
  ASSERT_TRUE(eventually([&] { return client.state(id) == GoalState::kDone; }, 5s));
  EXPECT_EQ(client.result(id)->error_code(), ErrorCode::CANCELLED);
}

TEST(SimClock, FollowsTheClockTopic) {
  Node pub_node("sim", test_domain(4));
  Node sub_node("service", test_domain(4));
  auto pub = pub_node.publisher<rosgraph_msgs::msg::Clock>("clock", Qos::latched());
  SimClock clock(sub_node);
  ASSERT_TRUE(pub->wait_for_subscribers(1, 5s));
  rosgraph_msgs::msg::Clock c;
  c.clock(to_msg(1500ms));
  pub->publish(c);
  ASSERT_TRUE(clock.wait_for_clock(5s));
  EXPECT_EQ(clock.now(), 1500ms);
  c.clock(to_msg(1000ms));  // an old sample never moves it back
  pub->publish(c);
  ASSERT_TRUE(eventually([&] { return clock.ticks() == 2; }, 5s));
  EXPECT_EQ(clock.now(), 1500ms);
}

TEST(TimeMsg, RoundTripsNanoseconds) {
  for (auto t : {Nanos{0}, Nanos{1}, Nanos{999'999'999}, Nanos{1'000'000'000}, Nanos{123'456'789'012}}) {
    EXPECT_EQ(from_msg(to_msg(t)), t);
  }
  EXPECT_EQ(to_msg(1500ms).sec(), 1);
  EXPECT_EQ(to_msg(1500ms).nanosec(), 500'000'000u);
}

}  // namespace
}  // namespace tiago::dds
