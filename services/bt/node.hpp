#pragma once
/// @file
/// Tree nodes: the tick/halt protocol, ports, and the base classes of the
/// four kinds of node (actions, conditions, controls, decorators).
///
/// A parent ticks a child; the child answers kRunning (not done yet: tick
/// me again), kSuccess or kFailure. kIdle is the state of a node that has
/// not been ticked since it last finished or was halted; tick() never
/// returns it. A parent that no longer needs a running child halts it
/// (Timeout, a ReactiveSequence whose condition fails, the tree's halt()):
/// the child stops what it started and becomes kIdle. When a control or
/// decorator finishes, it resets its children to kIdle, so a finished
/// subtree can be ticked afresh.

#include "services/bt/blackboard.hpp"
#include "services/bt/ports.hpp"

#include <any>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <typeindex>
#include <vector>

namespace tiago::bt {

enum class Status { kIdle, kRunning, kSuccess, kFailure };

/// "IDLE", "RUNNING", "SUCCESS", "FAILURE" (BehaviorTree.CPP's spelling).
std::string_view to_string(Status status);

enum class NodeKind { kAction, kCondition, kControl, kDecorator, kSubTree };

/// "Action", "Condition", "Control", "Decorator", "SubTree".
std::string_view to_string(NodeKind kind);

class Node;
/// Called on every change of a node's status (from the ticking thread).
using StatusCallback = std::function<void(const Node& node, Status previous, Status current)>;

/// What the nodes of one tree share besides the blackboard.
struct TreeContext {
  /// The tree's time in seconds (simulation time in the mission, a fake in
  /// tests); empty if the tree was given none.
  std::function<double()> clock;
};

/// A port's value in one node: a blackboard key, or a converted literal.
struct PortValue {
  std::string key;  ///< the blackboard key of a {key}; empty for a literal
  std::any literal;
};

/// Everything a node is constructed with. The XML loader fills it in;
/// nodes built in code need only a name (a fresh blackboard is made).
struct NodeConfig {
  std::string name;    ///< the XML's `name` attribute, else the type
  std::string type;    ///< the registered type ID ("Sequence", "MoveTo")
  std::string source;  ///< the XML file (or "<string>"), for messages
  int line{0};         ///< the element's line in `source`; 0 if none
  std::shared_ptr<Blackboard> blackboard;
  std::shared_ptr<const TreeContext> context;
  PortList ports;  ///< the type's declared ports
  std::map<std::string, PortValue, std::less<>> port_values;
};

class Node {
 public:
  explicit Node(NodeConfig config);
  virtual ~Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  /// Ticks the node once and records its answer. If the node throws, it
  /// is halted (the running nodes below it are stopped) and left kIdle, and
  /// the exception passed on; a leaf that throws on its first tick must
  /// clean up after itself.
  /// @throws std::logic_error if the node answers kIdle; whatever the node
  /// itself throws (e.g. a port read).
  Status tick();

  /// Stops the node if it is running (its halt logic runs once) and makes
  /// it kIdle; on a node that is not running it only resets the status.
  void halt();

  Status status() const { return status_; }
  const std::string& name() const { return config_.name; }
  const std::string& type() const { return config_.type; }
  int line() const { return config_.line; }
  virtual NodeKind kind() const = 0;
  /// The children, first to last (empty for leaves).
  virtual std::span<const std::unique_ptr<Node>> children() const { return {}; }

  /// "MoveTo 'to the table' (mission.xml:12)", for messages.
  std::string describe() const;

  Blackboard& blackboard() const { return *config_.blackboard; }
  const std::shared_ptr<Blackboard>& blackboard_ptr() const { return config_.blackboard; }
  const NodeConfig& config() const { return config_; }

  /// The tree's time in seconds.
  /// @throws std::logic_error if the tree was loaded without a clock.
  double now() const;

  /// The value of input port `port`: its literal, its default, or the value
  /// of its {key}. A blackboard string (a SubTree's literal) is converted.
  /// @throws std::logic_error if the type has no such input port, or it is
  /// declared with another type than T.
  /// @throws std::runtime_error if the {key} is not set or holds another
  /// type; the message names this node, the port and the key.
  template <class T>
  T get_input(std::string_view port) const {
    return std::any_cast<T>(read_port(port, typeid(T), true));
  }

  /// As get_input, but nothing if the port's {key} is not set yet.
  template <class T>
  std::optional<T> try_input(std::string_view port) const {
    std::any value = read_port(port, typeid(T), false);
    if (!value.has_value()) return std::nullopt;
    return std::any_cast<T>(std::move(value));
  }

  /// Writes `value` to output port `port`'s {key}. Returns false, writing
  /// nothing, if the XML left the port out.
  /// @throws std::logic_error if the type has no such output port, or it is
  /// declared with another type than T.
  /// @throws std::runtime_error if the key holds a value of another type.
  template <class T>
  bool set_output(std::string_view port, T value) {
    return write_port(port, std::any(std::move(value)));
  }

 protected:
  /// The node's work for one tick.
  virtual Status do_tick() = 0;
  /// Called by halt() only while the node is kRunning.
  virtual void do_halt() {}

 private:
  friend class Tree;
  void set_status(Status status);
  const PortInfo& port_info(std::string_view port, std::type_index wanted) const;
  std::any read_port(std::string_view port, std::type_index wanted, bool required) const;
  bool write_port(std::string_view port, std::any value);

  NodeConfig config_;
  Status status_{Status::kIdle};
  const StatusCallback* observer_{nullptr};  // owned by the Tree
};

/// A synchronous action: do_tick() does the work and answers kSuccess or
/// kFailure (or kRunning, but then nothing stops it on halt: use
/// StatefulAction for anything that takes time).
class ActionNode : public Node {
 public:
  using Node::Node;
  NodeKind kind() const override { return NodeKind::kAction; }
};

/// A condition: a question about the world or the blackboard, answered at
/// once. Never runs, so never needs halting.
class ConditionNode : public Node {
 public:
  using Node::Node;
  NodeKind kind() const override { return NodeKind::kCondition; }

 protected:
  virtual bool check() = 0;

 private:
  Status do_tick() final { return check() ? Status::kSuccess : Status::kFailure; }
};

/// An action that takes several ticks (BehaviorTree.CPP v4's
/// StatefulActionNode): on_start() on the first tick (sends a request,
/// say), on_running() on the following ones while it answers kRunning
/// (polls the reply), on_halted() once if it is halted while running
/// (cancels the request). The DDS service actions derive from this.
class StatefulAction : public ActionNode {
 public:
  using ActionNode::ActionNode;

 protected:
  virtual Status on_start() = 0;
  virtual Status on_running() = 0;
  virtual void on_halted() = 0;

 private:
  Status do_tick() final { return status() == Status::kRunning ? on_running() : on_start(); }
  void do_halt() final { on_halted(); }
};

/// An action whose tick is a function (Factory::register_simple_action).
class SimpleAction final : public ActionNode {
 public:
  SimpleAction(NodeConfig config, std::function<Status(Node&)> tick)
      : ActionNode(std::move(config)), tick_(std::move(tick)) {}

 private:
  Status do_tick() override { return tick_(*this); }
  std::function<Status(Node&)> tick_;
};

/// A condition that is a predicate (Factory::register_simple_condition).
class SimpleCondition final : public ConditionNode {
 public:
  SimpleCondition(NodeConfig config, std::function<bool(Node&)> check)
      : ConditionNode(std::move(config)), check_(std::move(check)) {}

 private:
  bool check() override { return check_(*this); }
  std::function<bool(Node&)> check_;
};

/// A node with one or more children.
class ControlNode : public Node {
 public:
  using Node::Node;
  NodeKind kind() const override { return NodeKind::kControl; }
  void add_child(std::unique_ptr<Node> child);
  std::span<const std::unique_ptr<Node>> children() const override { return children_; }

 protected:
  Node& child(std::size_t i) { return *children_[i]; }
  std::size_t child_count() const { return children_.size(); }
  /// Halts the running children and makes every child kIdle.
  void reset_children();
  void do_halt() override { reset_children(); }

 private:
  std::vector<std::unique_ptr<Node>> children_;
};

/// A node with exactly one child.
class DecoratorNode : public Node {
 public:
  using Node::Node;
  NodeKind kind() const override { return NodeKind::kDecorator; }
  void set_child(std::unique_ptr<Node> child) { child_ = std::move(child); }
  std::span<const std::unique_ptr<Node>> children() const override {
    return child_ ? std::span<const std::unique_ptr<Node>>(&child_, 1) : std::span<const std::unique_ptr<Node>>();
  }

 protected:
  /// @throws std::logic_error if the child was never set.
  Node& child();
  void do_halt() override { child().halt(); }

 private:
  std::unique_ptr<Node> child_;
};

}  // namespace tiago::bt
