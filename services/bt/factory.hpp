#pragma once
/// @file
/// The node types a tree may use, and trees loaded from XML in the
/// BehaviorTree.CPP v4 format (see services/bt/README.md), so that they
/// can be read and edited with the tools made for it (Groot2).

#include "services/bt/node.hpp"
#include "services/bt/tree.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tiago::bt {

/// A tree that cannot be loaded: malformed XML, an unknown node type, a
/// missing or unknown port, a literal that is not of the port's type, an
/// unknown SubTree... The message reads "file:line: what".
class LoadError : public std::runtime_error {
 public:
  LoadError(std::string source, int line, const std::string& what);
  const std::string& source() const { return source_; }
  /// The XML line; 0 if the error is not about one (e.g. unreadable file).
  int line() const { return line_; }

 private:
  std::string source_;
  int line_;
};

struct TreeOptions {
  /// The main tree's blackboard (to share values with the caller); a new
  /// one if null.
  std::shared_ptr<Blackboard> blackboard;
  /// The tree's time in seconds: simulation time in the mission, a fake in
  /// tests. Needed by Timeout (and by nodes that call Node::now()).
  std::function<double()> clock;
  /// The <BehaviorTree> to run; empty: the root's main_tree_to_execute, or
  /// the only tree of the file.
  std::string tree_id;
};

/// Makes a node from its config (the registered ports and the XML's values
/// for them filled in).
using NodeBuilder = std::function<std::unique_ptr<Node>(NodeConfig config)>;

class Factory {
 public:
  /// A factory that knows the built-in types: Sequence, SequenceWithMemory,
  /// ReactiveSequence, Fallback, ReactiveFallback, Parallel, Inverter,
  /// ForceSuccess, ForceFailure, RetryUntilSuccessful, Timeout,
  /// AlwaysSuccess, AlwaysFailure (and SubTree, which is not a type).
  Factory();

  /// Registers type `id`, built by `build` with `ports`.
  /// @throws std::invalid_argument if `id` is taken, reserved by the
  /// format (SubTree, BehaviorTree...) or empty.
  void register_builder(std::string id, PortList ports, NodeBuilder build);

  /// Registers node class T as type `id`. T is constructed from
  /// (NodeConfig, args...): `args` are copied into the factory, pass
  /// std::ref(x) for a reference (a DDS client, say). T's ports are
  /// `T::provided_ports()` if it has one, else none.
  template <class T, class... Args>
  void register_node(std::string id, Args... args) {
    PortList ports;
    if constexpr (requires { T::provided_ports(); }) ports = T::provided_ports();
    register_builder(std::move(id), std::move(ports),
                     [args...](NodeConfig config) { return std::make_unique<T>(std::move(config), args...); });
  }

  /// Registers an action whose tick is `tick` (it may read and write its
  /// ports through the Node). It cannot be halted: an action that runs
  /// over several ticks should be a StatefulAction.
  void register_simple_action(std::string id, std::function<Status(Node&)> tick, PortList ports = {});

  /// Registers a condition: success if `check` returns true.
  void register_simple_condition(std::string id, std::function<bool(Node&)> check, PortList ports = {});

  bool has(std::string_view id) const { return types_.contains(id); }
  /// The registered type IDs, sorted.
  std::vector<std::string> types() const;
  /// The ports of type `id`.
  /// @throws std::out_of_range if `id` is not registered.
  const PortList& ports(std::string_view id) const;

  /// Loads the tree in `xml`; `source` names it in error messages.
  /// @throws LoadError (the file and line, what is wrong).
  Tree load_text(std::string_view xml, const TreeOptions& options = {}, std::string source = "<string>") const;

  /// Loads the tree in `file`.
  /// @throws LoadError if it cannot be read or loaded.
  Tree load_file(const std::filesystem::path& file, const TreeOptions& options = {}) const;

 private:
  struct Manifest {
    PortList ports;
    NodeBuilder build;
  };
  class Loader;  // the XML reader (factory.cpp)
  std::map<std::string, Manifest, std::less<>> types_;
};

}  // namespace tiago::bt
