#include "services/bt/control_nodes.hpp"

#include <stdexcept>

namespace tiago::bt {

Status Sequence::do_tick() {
  while (current_ < child_count()) {
    const Status result = child(current_).tick();
    if (result == Status::kRunning) return Status::kRunning;
    if (result == Status::kFailure) {
      reset_children();
      if (!keep_index_on_failure_) current_ = 0;
      return Status::kFailure;
    }
    ++current_;
  }
  reset_children();
  current_ = 0;
  return Status::kSuccess;
}

void Sequence::do_halt() {
  reset_children();
  current_ = 0;
}

namespace {

/// ReactiveSequence (`stop_on` kFailure) and ReactiveFallback (kSuccess).
Status tick_reactive(std::span<const std::unique_ptr<Node>> children, Status stop_on) {
  for (std::size_t i = 0; i < children.size(); ++i) {
    const Status result = children[i]->tick();
    if (result == Status::kRunning) {
      // Only one child runs at a time: the one further on that ran before
      // an earlier child started running is stopped.
      for (std::size_t j = i + 1; j < children.size(); ++j) children[j]->halt();
      return Status::kRunning;
    }
    if (result == stop_on) {
      for (const auto& c : children) c->halt();
      return stop_on;
    }
  }
  for (const auto& c : children) c->halt();
  return stop_on == Status::kFailure ? Status::kSuccess : Status::kFailure;
}

}  // namespace

Status ReactiveSequence::do_tick() { return tick_reactive(children(), Status::kFailure); }

Status ReactiveFallback::do_tick() { return tick_reactive(children(), Status::kSuccess); }

Status Fallback::do_tick() {
  while (current_ < child_count()) {
    const Status result = child(current_).tick();
    if (result == Status::kRunning) return Status::kRunning;
    if (result == Status::kSuccess) {
      reset_children();
      current_ = 0;
      return Status::kSuccess;
    }
    ++current_;
  }
  reset_children();
  current_ = 0;
  return Status::kFailure;
}

void Fallback::do_halt() {
  reset_children();
  current_ = 0;
}

PortList Parallel::provided_ports() {
  return {input_port<int>("success_count", -1, "children that must succeed; negative: n + 1 + value (-1: all)"),
          input_port<int>("failure_count", 1, "children whose failure fails the node; negative as success_count")};
}

std::size_t Parallel::threshold(std::string_view port) const {
  const int n = static_cast<int>(children().size());
  const int value = get_input<int>(port);
  const int count = value < 0 ? n + 1 + value : value;
  if (count < 1 || count > n)
    throw std::runtime_error(describe() + ": " + std::string(port) + "=" + std::to_string(value) +
                             " is not a count of its " + std::to_string(n) + " children");
  return static_cast<std::size_t>(count);
}

Status Parallel::do_tick() {
  const std::size_t n = child_count();
  const std::size_t success_threshold = threshold("success_count");
  const std::size_t failure_threshold = threshold("failure_count");
  std::size_t successes = 0;
  std::size_t failures = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Node& c = child(i);
    // A child that finished keeps its answer until the Parallel finishes.
    const Status result = c.status() == Status::kSuccess || c.status() == Status::kFailure ? c.status() : c.tick();
    if (result == Status::kSuccess) ++successes;
    if (result == Status::kFailure) ++failures;
    // Decided: the children after this one are not started.
    if (successes >= success_threshold) {
      reset_children();
      return Status::kSuccess;
    }
    if (failures >= failure_threshold || n - failures < success_threshold) {
      reset_children();
      return Status::kFailure;
    }
  }
  return Status::kRunning;
}

}  // namespace tiago::bt
