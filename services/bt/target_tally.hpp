#pragma once
/// @file
/// What a mission tree did with its targets (the jars it is to carry):
/// carried, or given up. Two leaves record it, `TargetCarried [target]` at
/// the end of a carry and `TargetGivenUp [target]` on the give-up path;
/// the program that runs the tree reads the tally when the tree ends, so a
/// tree that "succeeds" after giving up a jar is still reported as a
/// mission that fell short. No DDS: plain bookkeeping.

#include "services/bt/factory.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace tiago::bt {

class TargetTally {
 public:
  /// Records `target` as carried (in the order of the calls).
  void carried(std::string target) { carried_.push_back(std::move(target)); }
  /// Records `target` as given up.
  void given_up(std::string target) { given_up_.push_back(std::move(target)); }

  const std::vector<std::string>& carried() const { return carried_; }
  const std::vector<std::string>& given_up() const { return given_up_; }

  /// Whether every one of `total` targets was carried and none given up.
  bool complete(std::size_t total) const { return given_up_.empty() && carried_.size() >= total; }

  /// "carried 2 of 3 targets (gave up: jam_purple)"; targets neither
  /// carried nor given up (the tree failed or was stopped before them) are
  /// counted as "not reached: N".
  std::string summary(std::size_t total) const;

 private:
  std::vector<std::string> carried_;
  std::vector<std::string> given_up_;
};

/// Registers `TargetCarried` and `TargetGivenUp` (port `target`: the
/// target's name, a {key} say), which record into `tally` and succeed,
/// and the condition `TargetIsCarried` (the same port): whether `tally`
/// has it carried, so that a second pass skips what the first carried.
/// `tally` must outlive the trees.
void register_target_nodes(Factory& factory, TargetTally& tally);

/// A tree's targets: the distinct targets of its TargetCarried nodes (one
/// in each instance of a carry subtree; a target carried in two passes
/// counts once). A node whose target is a {key} not yet set counts alone.
std::size_t count_targets(const Tree& tree);

}  // namespace tiago::bt
