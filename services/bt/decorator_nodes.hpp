#pragma once
/// @file
/// The decorators and SubTree, with BehaviorTree.CPP v4's semantics.

#include "services/bt/node.hpp"

namespace tiago::bt {

/// Success <-> failure; running stays running.
class Inverter : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;

 private:
  Status do_tick() override;
};

/// Succeeds whenever the child finishes; running stays running.
class ForceSuccess : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;

 private:
  Status do_tick() override;
};

/// Fails whenever the child finishes; running stays running.
class ForceFailure : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;

 private:
  Status do_tick() override;
};

/// Ticks the child until it succeeds, at most `num_attempts` times (-1: no
/// limit); fails when the last attempt fails. Unlike BehaviorTree.CPP, a
/// failed attempt is retried on the next tick, not within the same one, so
/// a tick never loops and a Timeout or a halt can always stop the retries.
class RetryUntilSuccessful : public DecoratorNode {
 public:
  using DecoratorNode::DecoratorNode;
  static PortList provided_ports();

 private:
  Status do_tick() override;
  void do_halt() override;
  int failed_attempts_{0};
};

/// Fails, halting the child, when the child is still running `msec`
/// milliseconds of the tree's clock after the first tick. The time is
/// checked before the child is ticked, so a timed-out child is not ticked
/// again.
class Timeout : public DecoratorNode {
 public:
  /// @throws std::invalid_argument if the tree has no clock.
  explicit Timeout(NodeConfig config);
  static PortList provided_ports();

 private:
  Status do_tick() override;
  double started_s_{0};
};

/// Runs another <BehaviorTree> of the file with a blackboard of its own,
/// remapped to its parent's by its attributes: `param="{parent_key}"` makes
/// the subtree's `param` the parent's `parent_key`, `param="{=}"` the
/// parent's `param`, `param="literal"` sets the string "literal" in the
/// subtree's blackboard, and `_autoremap="true"` shares every other key.
class SubTree : public DecoratorNode {
 public:
  SubTree(NodeConfig config, std::string tree_id)
      : DecoratorNode(std::move(config)), tree_id_(std::move(tree_id)) {}
  NodeKind kind() const override { return NodeKind::kSubTree; }
  /// The ID of the <BehaviorTree> it runs.
  const std::string& tree_id() const { return tree_id_; }

 private:
  Status do_tick() override;
  std::string tree_id_;
};

}  // namespace tiago::bt
