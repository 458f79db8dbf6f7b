#pragma once
/// @file
/// A loaded behaviour tree: its nodes, its blackboard, and ticking.

#include "services/bt/node.hpp"

#include <functional>
#include <memory>

namespace tiago::bt {

class Tree {
 public:
  /// A tree over `root`, whose nodes use `blackboard` (the main tree's).
  /// @throws std::invalid_argument if either is null.
  Tree(std::unique_ptr<Node> root, std::shared_ptr<Blackboard> blackboard);
  Tree(Tree&&) noexcept = default;
  Tree& operator=(Tree&&) noexcept;
  /// Halts the tree, so that no action is left running.
  ~Tree();

  /// Ticks the root once. If a node throws, the tree is halted (no action
  /// is left running) and the exception passed on.
  Status tick_once();

  /// Ticks until the root is no longer running or `max_ticks` ticks were
  /// made, calling `between_ticks` (wait, advance a clock) after each tick
  /// that answered kRunning but the last. Returns the last answer: kRunning
  /// if the ticks ran out (the tree is left running; halt() it if needed).
  Status tick_until_done(int max_ticks, const std::function<void()>& between_ticks = {});

  /// Halts every running node; all become kIdle.
  void halt();

  Status status() const { return root_->status(); }
  Node& root() { return *root_; }
  const Node& root() const { return *root_; }
  Blackboard& blackboard() const { return *blackboard_; }

  /// Calls `visit` for every node, parents before children, with its depth
  /// (the root is 0); a SubTree's nodes follow it.
  void visit(const std::function<void(const Node& node, int depth)>& visit) const;

  /// The number of nodes.
  std::size_t size() const;

  /// Observes every status change from now on (a mission logger, a status
  /// topic); replaces the previous callback. Empty: no observer.
  void set_status_callback(StatusCallback callback);

 private:
  std::unique_ptr<Node> root_;
  std::shared_ptr<Blackboard> blackboard_;
  // Held by pointer so that the nodes' pointers to it survive moves.
  std::unique_ptr<StatusCallback> callback_;
};

}  // namespace tiago::bt
