#pragma once
/// @file
/// A joint-space path for the torso lift and the arm round what a straight
/// motion would hit: RRT-Connect (Kuffner and LaValle, "RRT-Connect: an
/// efficient approach to single-query path planning", ICRA 2000) from
/// OMPL over the planned joints within their limits, every edge checked
/// with ArmChecker::check_motion, then shortened by shortcutting (Geraerts
/// and Overmars, "Creating high-quality paths for motion planning", IJRR
/// 26(8), 2007: a greedy pass to the furthest visible vertex, then random
/// partial shortcuts). Seeded: the same request gives the same path. Knows
/// nothing of DDS and logs nothing.

#include "services/manipulation/motion_check.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace tiago::manipulation {

struct JointPlannerConfig {
  /// The joints planned; every other joint takes the goal's value.
  std::vector<std::string> joints{"torso_lift_joint", "arm_1_joint", "arm_2_joint", "arm_3_joint",
                                  "arm_4_joint",      "arm_5_joint", "arm_6_joint", "arm_7_joint"};
  /// RRT-Connect's iterations: the budget that decides whether there is a
  /// path, the same on every machine however loaded (a wall-time budget
  /// made the same request plan or fail with the load: 1,558 to 10,170
  /// iterations in 0.5 s in one stock mission). The stock mission's paths
  /// took 1 to 3,705; a candidate stand pose with none spent the budget.
  int max_iterations{5000};
  double time_limit_s{5.0};     ///< wall time, s: a guard against a hang only, never what decides
  double max_step{0.02};        ///< rad (m for the torso) between checked configurations
  double range{0.5};            ///< RRT-Connect's longest edge, in the joint space's metric (rad)
  int shortcut_attempts{60};    ///< random partial shortcuts after the greedy pass
  std::uint32_t seed{1};        ///< of the sampler, the planner and the shortcutting
};

enum class JointPlanError {
  kOk,
  kStartInCollision,
  kGoalInCollision,
  kNoPath,    ///< none found within the iteration budget (or the guard's time)
  kInvalid,   ///< configurations of the wrong size, unknown joint
};
const char* to_string(JointPlanError e);

struct JointPath {
  JointPlanError error{JointPlanError::kOk};
  std::string message;                    ///< why not; empty on success
  std::vector<Eigen::VectorXd> waypoints; ///< after the start, the goal last (every moving joint)
  double seconds{0};                      ///< wall time spent
  double length{0};                       ///< Euclidean joint travel, start to goal (rad, torso m)
};

/// A collision-free path from `start` to `goal` (every moving joint,
/// Kinematics order), each leg a straight joint motion that
/// checker.check_motion finds free.
JointPath plan_joint_path(const ArmChecker& checker, const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                          const JointPlannerConfig& config = {});

}  // namespace tiago::manipulation
