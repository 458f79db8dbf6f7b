#pragma once
/// @file
/// Scripted leaves for the tests: each answers from the Probe named like
/// the node, and counts its ticks, starts and halts.

#include "services/bt/factory.hpp"

#include <deque>
#include <map>
#include <string>

namespace tiago::bt::testing {

constexpr Status kRunning = Status::kRunning;
constexpr Status kSuccess = Status::kSuccess;
constexpr Status kFailure = Status::kFailure;

struct Probe {
  std::deque<Status> script;          ///< the next answers, first first
  Status then{Status::kSuccess};      ///< the answer once the script is used up
  int ticks{0};
  int starts{0};
  int halts{0};

  Status next() {
    ++ticks;
    if (script.empty()) return then;
    const Status s = script.front();
    script.pop_front();
    return s;
  }
};

using Probes = std::map<std::string, Probe>;

/// <Step name="x"/>: a StatefulAction answering from probes["x"].
class ScriptedAction : public StatefulAction {
 public:
  ScriptedAction(NodeConfig config, Probes& probes) : StatefulAction(std::move(config)), probe_(probes[name()]) {}

 private:
  Status on_start() override {
    ++probe_.starts;
    return probe_.next();
  }
  Status on_running() override { return probe_.next(); }
  void on_halted() override { ++probe_.halts; }
  Probe& probe_;
};

/// A factory with Step (ScriptedAction) and Check (a condition: success
/// while its probe answers kSuccess).
inline Factory make_factory(Probes& probes) {
  Factory factory;
  factory.register_node<ScriptedAction>("Step", std::ref(probes));
  factory.register_simple_condition("Check", [&probes](Node& node) { return probes[node.name()].next() == Status::kSuccess; });
  return factory;
}

/// A config with only a name, for nodes built in code.
inline NodeConfig named(std::string name) {
  NodeConfig config;
  config.name = std::move(name);
  return config;
}

/// `body` wrapped in a one-tree document.
inline std::string xml_tree(const std::string& body) {
  return "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"Main\">\n" + body + "\n</BehaviorTree>\n</root>\n";
}

}  // namespace tiago::bt::testing
