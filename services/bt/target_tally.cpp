#include "services/bt/target_tally.hpp"

#include "services/bt/tree.hpp"

#include <algorithm>
#include <set>

namespace tiago::bt {

namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

std::string TargetTally::summary(std::size_t total) const {
  const std::size_t accounted = carried_.size() + given_up_.size();
  std::string s = "carried " + std::to_string(carried_.size()) + " of " + std::to_string(total) + " targets";
  std::vector<std::string> notes;
  if (!given_up_.empty()) notes.push_back("gave up: " + joined(given_up_));
  if (accounted < total) notes.push_back("not reached: " + std::to_string(total - accounted));
  if (!notes.empty()) {
    s += " (";
    for (std::size_t i = 0; i < notes.size(); ++i) s += (i ? "; " : "") + notes[i];
    s += ")";
  }
  return s;
}

void register_target_nodes(Factory& factory, TargetTally& tally) {
  const PortList ports{input_port<std::string>("target", "the target's name (a jar's label)")};
  factory.register_simple_action(
      "TargetCarried",
      [&tally](Node& n) {
        tally.carried(n.get_input<std::string>("target"));
        return Status::kSuccess;
      },
      ports);
  factory.register_simple_action(
      "TargetGivenUp",
      [&tally](Node& n) {
        tally.given_up(n.get_input<std::string>("target"));
        return Status::kSuccess;
      },
      ports);
  factory.register_simple_condition(
      "TargetIsCarried",
      [&tally](Node& n) {
        const auto target = n.get_input<std::string>("target");
        return std::ranges::find(tally.carried(), target) != tally.carried().end();
      },
      ports);
}

std::size_t count_targets(const Tree& tree) {
  std::set<std::string> named;
  std::size_t unnamed = 0;
  tree.visit([&](const Node& node, int) {
    if (node.type() != "TargetCarried") return;
    if (const auto target = node.try_input<std::string>("target")) named.insert(*target);
    else ++unnamed;
  });
  return named.size() + unnamed;
}

}  // namespace tiago::bt
