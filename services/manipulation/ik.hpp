#pragma once
/// @file
/// Inverse kinematics of the torso lift and the 7-DOF arm, on the same
/// kinematic description the simulator is built from (robot::Kinematics),
/// and the grasp-frame targets of a horizontal jar grasp. Knows nothing of
/// DDS.
///
/// The solver is damped least squares (Levenberg-Marquardt) with the
/// error-dependent damping of Sugihara, "Solvability-unconcerned inverse
/// kinematics by the Levenberg-Marquardt method", IEEE T-RO 27(5), 2011,
/// on the geometric Jacobian. Joint limits are kept by an active set: a
/// joint that a step would push through its limit is stopped there and the
/// step is solved again without it. A posture preference is pulled in the
/// Jacobian's null space. A solve that stalls restarts from a random
/// configuration drawn from a generator seeded per call, so that the same
/// request always gives the same answer.

#include "common/robot/kinematics.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace tiago::manipulation {

/// What a target constrains.
enum class IkGoal {
  kPose,      ///< position and orientation of the frame
  kPosition,  ///< position only; the orientation is left to the posture preference
};

enum class IkError {
  kOk,
  kOutOfReach,     ///< the target is further than the chain can stretch
  kNoConvergence,  ///< the iteration budget ran out (limits, or no configuration reaches it)
  kTimeout,        ///< the time budget ran out
  kInvalid,        ///< not a number, or a seed of the wrong size
};

const char* to_string(IkError e);

struct IkConfig {
  /// The frame (a link or a frame of the description) that is placed on the target.
  std::string frame{"hold_frame"};
  /// The joints the solver moves; every other joint keeps its seed value.
  std::vector<std::string> joints{"torso_lift_joint", "arm_1_joint", "arm_2_joint", "arm_3_joint",
                                  "arm_4_joint",      "arm_5_joint", "arm_6_joint", "arm_7_joint"};
  /// The null-space posture preference: a named pose of the description, or
  /// empty for the middle of each joint's range.
  std::string preferred_pose{};
  /// What a solution may miss the target by. Finer than the arm can hold
  /// (TaskConfig::fine_tolerance, 2 mrad at the shoulder, is 2 mm at the
  /// fingers), not finer: at 0.1 mm and 1 mrad, grasps a metre out at the
  /// corner of the worktops failed with "iteration budget spent ...
  /// closest 0.0004 m, 0.0002 rad from the target" (level 2, seed 8).
  double position_tolerance_m{5e-4};       ///< m
  double orientation_tolerance_rad{2e-3};  ///< rad
  /// How much 1 rad of orientation error weighs against 1 m of position
  /// error in the least squares (m/rad): about the wrist's lever arm.
  double orientation_weight_m{0.3};
  /// Damping added to Sugihara's error term, so that steps stay finite at
  /// singularities (in units of squared weighted error).
  double min_damping{1e-6};
  double max_step_rad{0.4};      ///< largest change of one joint per iteration, rad (or m for prismatic)
  double posture_gain{0.05};     ///< fraction of the posture error corrected per iteration, in the null space
  int max_iterations{60};        ///< per attempt (the seed, then each restart)
  int max_attempts{40};          ///< the seed plus the random restarts
  int stall_iterations{8};       ///< restart when the error shrank less than stall_ratio over this many
  double stall_ratio{0.5};
  double timeout_s{0};           ///< wall-time budget per solve, s; 0: none (the iteration budget only)
  std::uint32_t seed{1};         ///< of the restart generator, reseeded on every solve
};

struct IkResult {
  IkError error{IkError::kOk};
  std::string message;          ///< why it failed; empty on success
  bool success{false};
  Eigen::VectorXd q;            ///< every moving joint (Kinematics order); the best found on failure
  double position_error_m{0};   ///< of the frame, m
  double orientation_error_rad{0};  ///< rotation angle from the frame to the target, rad; 0 for kPosition
  int iterations{0};            ///< over all attempts
  int attempts{0};              ///< 1 when the seed converged
  double seconds{0};            ///< wall time spent
};

class IkSolver {
 public:
  /// @throws std::invalid_argument for an unknown frame, joint or preferred
  /// pose, a fixed joint in `joints`, a joint that does not move the frame,
  /// or a budget or tolerance that is not positive. Keeps its own copy of
  /// the kinematics.
  explicit IkSolver(const robot::Kinematics& kinematics, IkConfig config = {});

  /// Joint positions that put the frame on `target` (base_link), starting
  /// from `seed` (every moving joint, Kinematics order: joints outside
  /// config().joints keep their seed value; a seed outside the limits is
  /// clamped into them first). Never leaves the joint limits. Out of reach,
  /// no convergence, timeout and a bad seed or target are outcomes, not
  /// exceptions.
  IkResult solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, IkGoal goal = IkGoal::kPose) const;

  /// The frame's pose in base_link at q (every moving joint).
  /// @throws std::invalid_argument if q has the wrong size.
  Eigen::Isometry3d frame_pose(const Eigen::VectorXd& q) const;

  /// Whether every joint of config().joints is within its limits at q (with `slack`).
  bool within_limits(const Eigen::VectorXd& q, double slack = 1e-9) const;

  /// A configuration with the joints of config().joints drawn uniformly
  /// within their limits, the other joints from `base`.
  Eigen::VectorXd random_configuration(std::mt19937& rng, Eigen::VectorXd base) const;

  const IkConfig& config() const { return config_; }
  const robot::Kinematics& kinematics() const { return kinematics_; }
  /// The preferred posture (every moving joint).
  const Eigen::VectorXd& preferred() const { return preferred_; }
  /// An upper bound on how far the frame can be from the child link of the
  /// chain's first joint (torso_lift_link, at the seed), m: targets further
  /// away are kOutOfReach without iterating.
  double reach_m() const { return reach_m_; }

 private:
  /// The result of a request that cannot be solved without iterating (a
  /// seed of the wrong size, a target or seed not finite, a target out of
  /// reach), or nothing.
  std::optional<IkResult> refuse(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed) const;
  /// The geometric Jacobian of the frame, at `p` (base_link) for the link
  /// poses `poses`, into J: 6 rows (position, weighted orientation) or 3.
  void jacobian(const std::vector<Eigen::Isometry3d>& poses, const Eigen::Vector3d& p, Eigen::MatrixXd& J) const;
  /// One step of the chain's joints from q towards error e: damped least
  /// squares with damping `lambda`, the posture pull in the null space,
  /// the joints it would push through a limit stopped there, and no joint
  /// moving more than max_step_rad.
  struct Work {  ///< step()'s matrices, sized once a solve
    Eigen::MatrixXd Jf, H;
    Eigen::VectorXd dq, posture;
  };
  const Eigen::VectorXd& step(const Eigen::MatrixXd& J, const Eigen::VectorXd& e, const Eigen::VectorXd& q,
                              double lambda, Work& work) const;

  struct ChainJoint {
    int q_index;     ///< in the Kinematics q vector
    int link_index;  ///< the joint's child link: its z axis is the joint axis
    bool prismatic;
    double lower, upper;
  };
  robot::Kinematics kinematics_;
  IkConfig config_;
  std::vector<ChainJoint> chain_;
  int tip_link_{0};
  Eigen::Isometry3d tip_offset_{Eigen::Isometry3d::Identity()};  ///< frame in the tip link
  int reach_link_{0};  ///< the child link of the chain's first joint, the centre of the reach bound
  double reach_m_{0};
  Eigen::VectorXd preferred_;
};

/// The grasp-frame targets for a side grasp of a jar.
struct GraspTargets {
  Eigen::Isometry3d grasp{Eigen::Isometry3d::Identity()};      ///< hold_frame at the jar's centre
  Eigen::Isometry3d pre_grasp{Eigen::Isometry3d::Identity()};  ///< the same, backed off along the approach
  Eigen::Vector3d approach{1, 0, 0};                           ///< unit, the gripper's x axis, base_link
};

struct JarGraspConfig {
  double pre_grasp_distance_m{0.12};  ///< m back from the grasp along the approach
  /// Where the approach comes from (base_link, only x and y are used): the
  /// gripper points from here towards the jar.
  Eigen::Vector2d approach_from{0, 0};
  /// How far the gripper points down, rad, about the fingers' sliding axis
  /// (which stays horizontal, so the fingers still close level round the
  /// jar's side): the wrist and the forearm behind the fingers ride higher
  /// over the surface the jar stands on, and over its edge.
  double pitch_rad{0};
};

/// Targets for hold_frame that close the fingers horizontally round a jar
/// whose centre is at `jar_centre` (base_link, m): the gripper's x axis
/// (out of the wrist) points from config.approach_from towards the jar,
/// tilted down by config.pitch_rad, its y axis (the fingers' sliding axis)
/// is horizontal and its z axis points up (tilted alike).
/// @throws std::invalid_argument if the jar is within 1 cm (horizontally)
/// of approach_from, the pitch is not within (-pi/2, pi/2), or a value is
/// not finite.
GraspTargets jar_grasp(const Eigen::Vector3d& jar_centre, const JarGraspConfig& config = {});

}  // namespace tiago::manipulation
