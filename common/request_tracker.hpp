#pragma once
/// @file
/// Book-keeping of the goal/feedback/result/cancel request pattern, apart
/// from DDS so that it can be tested with a ManualClock: which goals a
/// client has out, which the server has acknowledged (feedback), which have
/// a result and which ran out of time. tiago::dds::ActionClient drives it.

#include "common/clock.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tiago {

enum class GoalState {
  kWaitingForServer,  ///< no server has matched yet; not sent
  kSent,              ///< sent, nothing heard back yet
  kActive,            ///< the server sent feedback
  kCancelling,        ///< cancel sent, waiting for the server's result
  kDone,              ///< a result arrived
  kTimedOut,          ///< the deadline passed without a result
  kUnknown,           ///< never started, or forgotten
};

const char* to_string(GoalState s);

/// True for states that will not change any more.
inline bool is_final(GoalState s) {
  return s == GoalState::kDone || s == GoalState::kTimedOut || s == GoalState::kUnknown;
}

class RequestTracker {
 public:
  /// Registers a new goal with its deadline `now + timeout`; returns its seq
  /// (1, 2, 3, ... per tracker).
  /// @throws std::invalid_argument if timeout is not positive.
  std::uint64_t start(Nanos now, Nanos timeout);

  /// The goal left the client (a server had matched).
  void mark_sent(std::uint64_t seq);
  /// Feedback arrived: the server is working on it.
  void on_feedback(std::uint64_t seq);
  /// A cancel was sent for a goal that is still open.
  void mark_cancelling(std::uint64_t seq);
  /// A result arrived. Returns false, and changes nothing, when the goal is
  /// unknown or already final (a duplicate, or a result after the timeout).
  bool on_result(std::uint64_t seq);

  /// Marks every open goal whose deadline is at or before `now` as timed out
  /// and returns them with the state each was in.
  std::vector<std::pair<std::uint64_t, GoalState>> expire(Nanos now);

  GoalState state(std::uint64_t seq) const;
  std::optional<Nanos> deadline(std::uint64_t seq) const;
  /// Goals waiting for a server to match, oldest first.
  std::vector<std::uint64_t> waiting_for_server() const;
  /// Drops a goal's record (after its owner read the final state).
  void forget(std::uint64_t seq);
  std::size_t open_count() const;

 private:
  struct Entry {
    GoalState state;
    Nanos deadline;
  };
  std::uint64_t next_seq_{1};
  std::map<std::uint64_t, Entry> goals_;
};

}  // namespace tiago
