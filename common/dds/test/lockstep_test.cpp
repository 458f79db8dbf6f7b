// A service's part in the lockstep, against a stand-in simulator in the same
// process (real DDS participants over shared memory).
#include "common/dds/lockstep.hpp"

#include "common/dds/action.hpp"

#include "common/dds/sim_clock.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace tiago::dds {
namespace {

using namespace std::chrono_literals;
using test::eventually;

/// Publishes clock ticks and keeps the newest acknowledgement of each participant.
struct StandInSimulator {
  explicit StandInSimulator(int domain)
      : node("stand_in_sim", NodeOptions{"shm", domain}),
        clock(node.publisher<rosgraph_msgs::msg::Clock>("clock", Qos::latched())),
        acks(node.latest<tiago_msgs::msg::ClockAck>("clock_ack", Qos::reliable(50))) {}
  void tick(Nanos t) {
    rosgraph_msgs::msg::Clock c;
    c.clock(to_msg(t));
    clock->publish(c);
  }
  Nanos acked() const { return acks->get() ? from_msg(acks->get()->stamp()) : Nanos{-1}; }
  /// Ticks `t` (again and again, as the simulator does) until it is acknowledged.
  bool tick_until_acked(Nanos t) {
    return eventually([&] {
      tick(t);
      return acked() == t;
    }, std::chrono::seconds(5));
  }
  Node node;
  std::unique_ptr<Publisher<rosgraph_msgs::msg::Clock>> clock;
  std::unique_ptr<Latest<tiago_msgs::msg::ClockAck>> acks;
};

TEST(LockstepParticipant, AcknowledgesEachTickAfterItsWorkAndNoneWhileHeld) {
  const int domain = test::test_domain(80);
  StandInSimulator sim(domain);
  Node node("service", NodeOptions{"shm", domain});
  std::atomic<int> ticks{0};
  LockstepParticipant p(node, "service", [&](Nanos) { ++ticks; });
  ASSERT_TRUE(sim.clock->wait_for_subscribers(1, 5s));
  ASSERT_TRUE(eventually([&] {
    sim.tick(10ms);
    return sim.acked() == 10ms;
  }, 5s));
  EXPECT_EQ(p.now(), 10ms);
  p.hold();
  sim.tick(20ms);
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(sim.acked(), 10ms) << "a held participant acknowledges nothing new";
  EXPECT_EQ(p.now(), 20ms);
  p.release();
  EXPECT_TRUE(eventually([&] { return sim.acked() == 20ms; }, 2s)) << "release acknowledges the newest tick";
  EXPECT_GE(ticks.load(), 2);
}

TEST(LockstepParticipant, OneStartedWhileTheSimulatorHoldsATickAnswersThatTick) {
  // A service that died, started again: the tick the simulator waits on
  // was sent before its reader existed. The clock is latched, so it gets it.
  const int domain = test::test_domain(19);
  StandInSimulator sim(domain);
  sim.tick(730ms);
  Node node("restarted", NodeOptions{"shm", domain});
  std::atomic<int> ticks{0};
  LockstepParticipant p(node, "restarted", [&](Nanos) { ++ticks; });
  EXPECT_TRUE(eventually([&] { return sim.acked() == 730ms; }, 5s)) << "the held tick was never answered";
  EXPECT_EQ(ticks.load(), 1);
}

TEST(LockstepParticipant, OneThatGetsReadyAfterTheHeldTickCameAnswersItThen) {
  // Its topics match a moment after the latched tick arrived: the tick is
  // refused, and no other comes while the simulator waits for this one.
  const int domain = test::test_domain(37);
  StandInSimulator sim(domain);
  sim.tick(730ms);
  Node node("restarted", NodeOptions{"shm", domain});
  std::atomic<bool> ready{false};
  std::atomic<int> ticks{0};
  LockstepParticipant p(node, "restarted", [&](Nanos) { ++ticks; }, true, [&] { return ready.load(); });
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(sim.acked(), Nanos{-1}) << "answered before it was ready";
  EXPECT_EQ(ticks.load(), 0);
  ready = true;
  EXPECT_TRUE(eventually([&] { return sim.acked() == 730ms; }, 2s)) << "the refused tick was never taken up";
  EXPECT_EQ(ticks.load(), 1);
}

TEST(LockstepParticipant, ATimedHoldGivesUpAndATokenReleasesOnlyItsOwnHold) {
  const int domain = test::test_domain(81);
  StandInSimulator sim(domain);
  Node node("service", NodeOptions{"shm", domain});
  LockstepParticipant p(node, "service", nullptr);
  ASSERT_TRUE(sim.clock->wait_for_subscribers(1, 5s));
  ASSERT_TRUE(eventually([&] {
    sim.tick(10ms);
    return sim.acked() == 10ms;
  }, 5s));
  const auto a = p.hold_for(300ms, "a test peer");
  p.hold_for(300ms, "another");
  sim.tick(20ms);
  p.release(a);
  p.release(a);  // twice: the second must not release the other hold
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(sim.acked(), 10ms);
  EXPECT_TRUE(eventually([&] { return sim.acked() == 20ms; }, 2s)) << "the other hold expired";
}

TEST(LockstepParticipant, JoinsOnlyOnceItsTopicsAreUp) {
  const int domain = test::test_domain(82);
  StandInSimulator sim(domain);
  Node node("service", NodeOptions{"shm", domain});
  std::atomic<bool> ready{false};
  LockstepParticipant p(node, "service", nullptr, true, [&] { return ready.load(); });
  ASSERT_TRUE(sim.clock->wait_for_subscribers(1, 5s));
  for (int i = 0; i < 5; ++i) {
    sim.tick(Nanos{0});
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_FALSE(sim.acks->get().has_value()) << "joined before it was ready";
  ready = true;
  EXPECT_TRUE(eventually([&] {
    sim.tick(Nanos{0});
    return sim.acks->get().has_value();
  }, 2s));
}

TEST(LockstepParticipant, ACancelHoldsTheSendersTickUntilTheServerHasIt) {
  const int domain = test::test_domain(83);
  StandInSimulator sim(domain);
  Node server_node("server", NodeOptions{"shm", domain});
  std::atomic<bool> has_goal{false}, has_cancel{false};
  // A slow server: the cancel takes 300 ms to be taken.
  NavigateServer server(
      server_node, "navigate", [&](NavigateServer&, const auto&) { has_goal = true; },
      [&](NavigateServer&, const auto&) {
        std::this_thread::sleep_for(300ms);
        has_cancel = true;
      });
  Node node("client", NodeOptions{"shm", domain});
  LockstepParticipant p(node, "client", nullptr);
  NavigateClient client(node, "navigate", p);
  ASSERT_TRUE(sim.clock->wait_for_subscribers(1, 5s));
  ASSERT_TRUE(eventually([&] {
    sim.tick(10ms);
    return sim.acked() == 10ms;
  }, 5s));
  const auto seq = client.send({}, 10s);
  ASSERT_TRUE(eventually([&] { return client.state(seq) == GoalState::kActive && has_goal; }, 5s));
  // Within one process DDS delivers in the sender's thread: the cancel is
  // sent from a thread of its own, which the slow server keeps 300 ms.
  std::thread canceller([&] { client.cancel(seq, &p); });
  std::this_thread::sleep_for(50ms);
  sim.tick(20ms);
  std::this_thread::sleep_for(150ms);
  EXPECT_EQ(sim.acked(), 10ms) << "acknowledged a tick before the server had the cancel";
  EXPECT_TRUE(eventually([&] { return sim.acked() == 20ms; }, 1s)) << "the cancel's receipt released the tick";
  EXPECT_TRUE(has_cancel.load());
  canceller.join();
}

// Navigation and manipulation take their requests through a LockstepServer:
// a goal that arrived early waits for the tick after the one it was sent
// in, so that what it makes the robot do does not hang on DDS's timing.
TEST(LockstepServer, HandsAGoalOnTheTickAfterItWasSentAndACancelOnTheTickAfterItCame) {
  const int domain = test::test_domain(87);
  StandInSimulator sim(domain);
  Node server_node("service", NodeOptions{"shm", domain});
  std::mutex m;
  std::vector<std::pair<Nanos, std::string>> handed;  // the tick, what
  std::atomic<NavigateLockstepServer*> server{nullptr};
  LockstepParticipant p(server_node, "service", [&](Nanos t) {
    if (!server) return;
    std::lock_guard lock(m);
    server.load()->cancels_due(t, [&](const GoalId&) { handed.emplace_back(t, "cancel"); });
    server.load()->goals_due(t, [&](const auto&) {
      handed.emplace_back(t, "goal");
      return true;
    });
  });
  NavigateLockstepServer lockstep_server(server_node, "navigate", p);
  server = &lockstep_server;
  Node client_node("client", NodeOptions{"shm", domain});
  ManualClock clock(30ms);  // the client sends in the tick of 30 ms
  NavigateClient client(client_node, "navigate", clock);
  ASSERT_TRUE(sim.clock->wait_for_subscribers(1, 5s));
  const auto tick = [&](Nanos t) { ASSERT_TRUE(sim.tick_until_acked(t)) << "tick " << to_seconds(t); };
  const auto seen = [&] {
    std::lock_guard lock(m);
    return handed;
  };
  tick(20ms);
  const auto seq = client.send({}, 10s);
  ASSERT_TRUE(eventually([&] { return client.state(seq) == GoalState::kActive; }, 5s)) << "the server has it";
  tick(30ms);
  EXPECT_TRUE(seen().empty()) << "a goal sent in this tick is not for this tick";
  tick(40ms);
  ASSERT_EQ(seen().size(), 1u);
  EXPECT_EQ(seen()[0], std::make_pair(Nanos{40ms}, std::string("goal")));
  clock.advance(15ms);
  client.cancel(seq);
  std::this_thread::sleep_for(200ms);  // the cancel arrives between two ticks
  tick(50ms);
  ASSERT_EQ(seen().size(), 2u);
  EXPECT_EQ(seen()[1], std::make_pair(Nanos{50ms}, std::string("cancel")));
}

// A tree started again after it died mid-request stops what it left
// running: its cancel_all cancels every goal the server started and has
// not answered, whoever sent it, on the tick after it was sent.
TEST(LockstepServer, ACancelWithoutAClientCancelsEveryGoalStartedAndNotYetAnswered) {
  const int domain = test::test_domain(67);
  StandInSimulator sim(domain);
  Node server_node("service", NodeOptions{"shm", domain});
  std::mutex m;
  std::vector<std::pair<Nanos, std::string>> cancelled;  // the tick, which goal
  std::vector<tiago_msgs::msg::NavigateGoal> started;
  std::atomic<NavigateLockstepServer*> server{nullptr};
  LockstepParticipant p(server_node, "service", [&](Nanos t) {
    if (!server) return;
    std::lock_guard lock(m);
    server.load()->cancels_due(t, [&](const GoalId& id) { cancelled.emplace_back(t, to_string(id)); });
    server.load()->goals_due(t, [&](const auto& g) {
      started.push_back(g);
      return true;
    });
  });
  NavigateLockstepServer lockstep_server(server_node, "navigate", p);
  server = &lockstep_server;
  Node client_node("client", NodeOptions{"shm", domain});
  ManualClock clock(10ms);
  NavigateClient first(client_node, "navigate", clock), second(client_node, "navigate", clock),
      successor(client_node, "navigate", clock);
  ASSERT_TRUE(sim.clock->wait_for_subscribers(1, 5s));
  const auto tick = [&](Nanos t) { ASSERT_TRUE(sim.tick_until_acked(t)) << "tick " << to_seconds(t); };
  const auto a = first.send({}, 10s), b = second.send({}, 10s), c = second.send({}, 10s);
  ASSERT_TRUE(eventually([&] {
    return first.state(a) == GoalState::kActive && second.state(b) == GoalState::kActive &&
           second.state(c) == GoalState::kActive;
  }, 5s));
  tick(20ms);
  std::string answered;
  {
    std::lock_guard lock(m);
    ASSERT_EQ(started.size(), 3u);
    tiago_msgs::msg::NavigateResult r;
    r.goal_id(started[1].goal_id());  // b is done: nothing to cancel
    answered = to_string(r.goal_id());
    lockstep_server.send_result(r);
  }
  clock.advance(15ms);  // sent in the tick of 25 ms
  ASSERT_TRUE(successor.cancel_all(5s)) << "the server confirms it has the cancel";
  tick(25ms);
  {
    std::lock_guard lock(m);
    EXPECT_TRUE(cancelled.empty()) << "a cancel sent in this tick is not for this tick";
  }
  tick(30ms);
  std::lock_guard lock(m);
  ASSERT_EQ(cancelled.size(), 2u);
  for (const auto& [t, id] : cancelled) {
    EXPECT_EQ(t, Nanos{30ms});
    EXPECT_NE(id, answered);
  }
  EXPECT_NE(cancelled[0].second, cancelled[1].second);
}

}  // namespace
}  // namespace tiago::dds
