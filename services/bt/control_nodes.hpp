#pragma once
/// @file
/// The control nodes, with BehaviorTree.CPP v4's semantics.

#include "services/bt/node.hpp"

namespace tiago::bt {

/// Ticks its children in order until one fails. A child that answers
/// kRunning is ticked again on the next tick, and the children before it,
/// which succeeded, are not (the seed's memory-enabled phases). Succeeds
/// when the last child does; fails as soon as one fails, and then starts
/// from the first child next time. SequenceWithMemory (keep_index_on_failure)
/// instead resumes at the child that failed.
class Sequence : public ControlNode {
 public:
  explicit Sequence(NodeConfig config, bool keep_index_on_failure = false)
      : ControlNode(std::move(config)), keep_index_on_failure_(keep_index_on_failure) {}

 private:
  Status do_tick() override;
  void do_halt() override;
  bool keep_index_on_failure_;
  std::size_t current_{0};
};

/// Ticks every child from the first on each tick, so earlier children
/// (conditions) are re-checked while a later one runs. When a child fails,
/// the running child is halted and the sequence fails; when a child runs,
/// any later child that was running is halted.
class ReactiveSequence : public ControlNode {
 public:
  using ControlNode::ControlNode;

 private:
  Status do_tick() override;
};

/// Ticks its children in order until one succeeds (tries alternatives).
/// Memory as in Sequence: a running child is resumed without re-ticking the
/// ones that failed before it. Fails when the last child fails.
class Fallback : public ControlNode {
 public:
  using ControlNode::ControlNode;

 private:
  Status do_tick() override;
  void do_halt() override;
  std::size_t current_{0};
};

/// Fallback ticking from the first child on every tick: when an earlier
/// child succeeds, the running later one is halted.
class ReactiveFallback : public ControlNode {
 public:
  using ControlNode::ControlNode;

 private:
  Status do_tick() override;
};

/// Ticks all children that have not finished on every tick. Succeeds when
/// `success_count` children have succeeded, fails when `failure_count`
/// have failed or success can no longer be reached; the children still
/// running are then halted. A negative count is counted from the number of
/// children: -1 (the default for success) is all of them.
class Parallel : public ControlNode {
 public:
  using ControlNode::ControlNode;
  static PortList provided_ports();

 private:
  Status do_tick() override;
  /// `count` as a number of children in 1..n.
  /// @throws std::runtime_error if it is out of range.
  std::size_t threshold(std::string_view port) const;
};

}  // namespace tiago::bt
