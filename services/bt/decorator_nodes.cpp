#include "services/bt/decorator_nodes.hpp"

#include <stdexcept>

namespace tiago::bt {
namespace {

/// Ticks `child`; if it finished, resets it and maps its answer.
Status tick_and_map(Node& child, Status on_success, Status on_failure) {
  const Status result = child.tick();
  if (result == Status::kRunning) return Status::kRunning;
  child.halt();
  return result == Status::kSuccess ? on_success : on_failure;
}

}  // namespace

Status Inverter::do_tick() { return tick_and_map(child(), Status::kFailure, Status::kSuccess); }

Status ForceSuccess::do_tick() { return tick_and_map(child(), Status::kSuccess, Status::kSuccess); }

Status ForceFailure::do_tick() { return tick_and_map(child(), Status::kFailure, Status::kFailure); }

PortList RetryUntilSuccessful::provided_ports() {
  return {input_port<int>("num_attempts", "attempts before failing; -1: no limit")};
}

Status RetryUntilSuccessful::do_tick() {
  const int attempts = get_input<int>("num_attempts");
  if (attempts < 1 && attempts != -1)
    throw std::runtime_error(describe() + ": num_attempts=" + std::to_string(attempts) + " is not a count (or -1)");
  const Status result = child().tick();
  if (result == Status::kRunning) return Status::kRunning;
  child().halt();
  if (result == Status::kSuccess) {
    failed_attempts_ = 0;
    return Status::kSuccess;
  }
  ++failed_attempts_;
  if (attempts != -1 && failed_attempts_ >= attempts) {
    failed_attempts_ = 0;
    return Status::kFailure;
  }
  return Status::kRunning;
}

void RetryUntilSuccessful::do_halt() {
  child().halt();
  failed_attempts_ = 0;
}

Timeout::Timeout(NodeConfig config) : DecoratorNode(std::move(config)) {
  if (!this->config().context->clock)
    throw std::invalid_argument("Timeout needs the tree's clock (TreeOptions::clock)");
}

PortList Timeout::provided_ports() {
  return {input_port<int>("msec", "time allowed to the child, in ms of the tree's clock")};
}

Status Timeout::do_tick() {
  const int msec = get_input<int>("msec");
  if (msec < 0) throw std::runtime_error(describe() + ": msec=" + std::to_string(msec) + " is negative");
  const double now_s = now();
  if (status() != Status::kRunning) {
    started_s_ = now_s;
  } else if (now_s - started_s_ >= msec * 1e-3) {
    child().halt();
    return Status::kFailure;
  }
  const Status result = child().tick();
  if (result != Status::kRunning) child().halt();
  return result;
}

Status SubTree::do_tick() {
  const Status result = child().tick();
  if (result != Status::kRunning) child().halt();
  return result;
}

}  // namespace tiago::bt
