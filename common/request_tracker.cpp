#include "common/request_tracker.hpp"

#include <stdexcept>

namespace tiago {

const char* to_string(GoalState s) {
  switch (s) {
    case GoalState::kWaitingForServer: return "waiting for server";
    case GoalState::kSent: return "sent";
    case GoalState::kActive: return "active";
    case GoalState::kCancelling: return "cancelling";
    case GoalState::kDone: return "done";
    case GoalState::kTimedOut: return "timed out";
    case GoalState::kUnknown: return "unknown";
  }
  return "?";
}

std::uint64_t RequestTracker::start(Nanos now, Nanos timeout) {
  if (timeout <= Nanos{0}) throw std::invalid_argument("RequestTracker::start: timeout must be positive");
  const auto seq = next_seq_++;
  goals_[seq] = Entry{GoalState::kWaitingForServer, now + timeout};
  return seq;
}

void RequestTracker::mark_sent(std::uint64_t seq) {
  auto it = goals_.find(seq);
  if (it != goals_.end() && it->second.state == GoalState::kWaitingForServer) it->second.state = GoalState::kSent;
}

void RequestTracker::on_feedback(std::uint64_t seq) {
  auto it = goals_.find(seq);
  if (it != goals_.end() && it->second.state == GoalState::kSent) it->second.state = GoalState::kActive;
}

void RequestTracker::mark_cancelling(std::uint64_t seq) {
  auto it = goals_.find(seq);
  if (it != goals_.end() && !is_final(it->second.state)) it->second.state = GoalState::kCancelling;
}

bool RequestTracker::on_result(std::uint64_t seq) {
  auto it = goals_.find(seq);
  if (it == goals_.end() || is_final(it->second.state)) return false;
  it->second.state = GoalState::kDone;
  return true;
}

std::vector<std::pair<std::uint64_t, GoalState>> RequestTracker::expire(Nanos now) {
  std::vector<std::pair<std::uint64_t, GoalState>> expired;
  for (auto& [seq, e] : goals_) {
    if (!is_final(e.state) && e.deadline <= now) {
      expired.emplace_back(seq, e.state);
      e.state = GoalState::kTimedOut;
    }
  }
  return expired;
}

GoalState RequestTracker::state(std::uint64_t seq) const {
  auto it = goals_.find(seq);
  return it == goals_.end() ? GoalState::kUnknown : it->second.state;
}

std::optional<Nanos> RequestTracker::deadline(std::uint64_t seq) const {
  auto it = goals_.find(seq);
  if (it == goals_.end()) return std::nullopt;
  return it->second.deadline;
}

std::vector<std::uint64_t> RequestTracker::waiting_for_server() const {
  std::vector<std::uint64_t> out;
  for (const auto& [seq, e] : goals_)
    if (e.state == GoalState::kWaitingForServer) out.push_back(seq);
  return out;
}

void RequestTracker::forget(std::uint64_t seq) { goals_.erase(seq); }

std::size_t RequestTracker::open_count() const {
  std::size_t n = 0;
  for (const auto& [seq, e] : goals_) n += is_final(e.state) ? 0 : 1;
  return n;
}

}  // namespace tiago
