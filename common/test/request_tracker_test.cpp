#include "common/request_tracker.hpp"

#include <gtest/gtest.h>

namespace tiago {
namespace {

using std::chrono::milliseconds;

TEST(RequestTracker, GoalMovesThroughItsStates) {
  ManualClock clock;
  RequestTracker t;
  auto id = t.start(clock.now(), milliseconds(500));
  EXPECT_EQ(t.state(id), GoalState::kWaitingForServer);
  EXPECT_EQ(t.waiting_for_server(), std::vector<std::uint64_t>{id});
  t.mark_sent(id);
  EXPECT_EQ(t.state(id), GoalState::kSent);
  EXPECT_TRUE(t.waiting_for_server().empty());
  t.on_feedback(id);
  EXPECT_EQ(t.state(id), GoalState::kActive);
  EXPECT_TRUE(t.on_result(id));
  EXPECT_EQ(t.state(id), GoalState::kDone);
  EXPECT_EQ(t.open_count(), 0u);
}

TEST(RequestTracker, TimesOutOnTheGivenClockOnly) {
  ManualClock clock;
  RequestTracker t;
  auto id = t.start(clock.now(), milliseconds(500));
  clock.advance(milliseconds(499));
  EXPECT_TRUE(t.expire(clock.now()).empty());
  EXPECT_EQ(t.state(id), GoalState::kWaitingForServer);
  clock.advance(milliseconds(1));
  auto expired = t.expire(clock.now());
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_EQ(expired[0].first, id);
  // The caller learns a server never took it, which is its error message.
  EXPECT_EQ(expired[0].second, GoalState::kWaitingForServer);
  EXPECT_EQ(t.state(id), GoalState::kTimedOut);
  EXPECT_TRUE(t.expire(clock.now()).empty()) << "a goal times out once";
}

TEST(RequestTracker, ResultAfterTimeoutIsIgnored) {
  ManualClock clock;
  RequestTracker t;
  auto id = t.start(clock.now(), milliseconds(10));
  t.mark_sent(id);
  clock.advance(milliseconds(20));
  auto expired = t.expire(clock.now());
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_EQ(expired[0].second, GoalState::kSent);
  EXPECT_FALSE(t.on_result(id));
  EXPECT_EQ(t.state(id), GoalState::kTimedOut);
}

TEST(RequestTracker, DuplicateAndUnknownResultsChangeNothing) {
  ManualClock clock;
  RequestTracker t;
  auto id = t.start(clock.now(), milliseconds(10));
  t.mark_sent(id);
  EXPECT_TRUE(t.on_result(id));
  EXPECT_FALSE(t.on_result(id));
  EXPECT_FALSE(t.on_result(id + 100));
  EXPECT_EQ(t.state(id + 100), GoalState::kUnknown);
}

TEST(RequestTracker, EachGoalHasItsOwnIdAndDeadline) {
  ManualClock clock;
  RequestTracker t;
  auto a = t.start(clock.now(), milliseconds(100));
  clock.advance(milliseconds(50));
  auto b = t.start(clock.now(), milliseconds(100));
  EXPECT_NE(a, b);
  clock.advance(milliseconds(60));
  auto expired = t.expire(clock.now());
  ASSERT_EQ(expired.size(), 1u);
  EXPECT_EQ(expired[0].first, a);
  EXPECT_EQ(t.state(b), GoalState::kWaitingForServer);
  EXPECT_EQ(*t.deadline(b), milliseconds(150));
}

TEST(RequestTracker, CancelledGoalStillEndsByResultOrTimeout) {
  ManualClock clock;
  RequestTracker t;
  auto id = t.start(clock.now(), milliseconds(100));
  t.mark_sent(id);
  t.mark_cancelling(id);
  EXPECT_EQ(t.state(id), GoalState::kCancelling);
  EXPECT_FALSE(is_final(t.state(id)));
  clock.advance(milliseconds(100));
  EXPECT_EQ(t.expire(clock.now()).size(), 1u);
}

TEST(RequestTracker, RejectsNonPositiveTimeout) {
  RequestTracker t;
  EXPECT_THROW(t.start(Nanos{0}, Nanos{0}), std::invalid_argument);
}

TEST(RequestTracker, ForgetDropsTheRecord) {
  RequestTracker t;
  auto id = t.start(Nanos{0}, milliseconds(1));
  t.forget(id);
  EXPECT_EQ(t.state(id), GoalState::kUnknown);
}

}  // namespace
}  // namespace tiago
