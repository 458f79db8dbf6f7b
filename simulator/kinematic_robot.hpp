#pragma once
/// @file
/// The robot's motion as the actuators allow it, without contact physics:
/// the differential-drive base under wheel-speed commands with the wheel
/// acceleration and speed limits, and rate-limited position servos for the
/// torso, arm, head and fingers. Prescribed motion of this kind is what
/// facts/simbody.md found exact and fastest for the base; contact physics
/// of the jars and the grasp come on top of it.

#include "common/robot/kinematics.hpp"
#include "simulator/world.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace tiago::sim {

class DiffDrive {
 public:
  DiffDrive(const robot::Base& base, Pose2 start);

  /// Target wheel speeds (rad/s), clamped to the wheel's maximum speed as
  /// the motor driver would. Returns a reason and changes nothing if a value
  /// is not finite.
  std::optional<std::string> command(double left, double right);
  /// Moves the wheels toward their targets within the acceleration limit
  /// and the base along the resulting arc.
  void step(double dt);
  /// Stops at once (a collision).
  void halt();

  const Pose2& pose() const { return pose_; }
  void set_pose(const Pose2& p) { pose_ = p; }
  double left_speed() const { return left_; }    ///< rad/s
  double right_speed() const { return right_; }  ///< rad/s
  double linear_velocity() const;   ///< m/s
  double angular_velocity() const;  ///< rad/s
  double distance_travelled() const { return distance_; }  ///< m, path length

 private:
  robot::Base base_;
  Pose2 pose_;
  double left_{0}, right_{0};
  double target_left_{0}, target_right_{0};
  double distance_{0};
};

/// What gravity asks of each moving joint, at a configuration.
struct JointLoads {
  Eigen::VectorXd gravity;  ///< N m (N) that gravity exerts about (along) each joint's axis
  Eigen::VectorXd inertia;  ///< kg m^2 (kg) each joint moves with the others still: the mass matrix's diagonal
};

/// A mass carried by a link (a held jar), at a point in base_link.
struct Payload {
  double mass{0};
  int link{-1};
  Eigen::Vector3d at{Eigen::Vector3d::Zero()};
};

/// Joint loads from the robot description alone: each link a point mass at
/// the centre of its shapes, plus the inertia of a solid sphere as wide as
/// its largest shape. The base stands upright, so gravity is -z of base_link.
class LoadModel {
 public:
  explicit LoadModel(const robot::Kinematics& kinematics);
  JointLoads loads(const Eigen::VectorXd& q, const Payload& payload = {}) const;

 private:
  const robot::Kinematics& kinematics_;
  std::vector<double> mass_, radius_;           ///< per link
  std::vector<Eigen::Vector3d> centre_;         ///< per link, in its frame
  std::vector<int> child_;                      ///< per moving joint: the link it moves
  std::vector<std::vector<bool>> moves_;        ///< [joint][link]: the joint carries the link
  std::vector<bool> prismatic_;                 ///< per moving joint
};

/// Position servos on every moving joint of the description, with its
/// speed and effort limits: a joint accelerates with what its effort leaves
/// over after holding its load against gravity, and one whose load exceeds
/// its effort sinks under it.
class JointServos {
 public:
  explicit JointServos(const robot::Kinematics& kinematics);

  /// Sets targets by name. Rejects, changing nothing, a command with an
  /// unknown joint, a non-finite value, mismatched lengths or a target
  /// outside the joint's range; max_velocity (optional, one per joint) is
  /// clamped to the joint's limit.
  std::optional<std::string> command(const std::vector<std::string>& names, const std::vector<double>& positions,
                                     const std::vector<double>& max_velocity);
  /// Moves every joint toward its target under `loads` (at the current
  /// positions) for dt.
  void step(double dt, const JointLoads& loads);

  const Eigen::VectorXd& positions() const { return q_; }
  const Eigen::VectorXd& velocities() const { return qd_; }
  const Eigen::VectorXd& targets() const { return target_; }
  /// N m (N) each motor applied in the last step: holding against gravity
  /// plus accelerating, within its limit.
  const Eigen::VectorXd& efforts() const { return effort_; }
  /// Joint index of each joint whose load exceeded its effort in the last step.
  const std::vector<int>& overloaded() const { return overloaded_; }
  void set_positions(const Eigen::VectorXd& q);
  /// Joint i is blocked at `position` (an object stops it): it stays there,
  /// with zero velocity, until its target moves away from the block.
  void hold(int i, double position);

 private:
  const robot::Kinematics& kinematics_;
  Eigen::VectorXd q_, qd_, target_, speed_, lower_, upper_, max_speed_, max_effort_, effort_;
  std::vector<int> overloaded_;
};

}  // namespace tiago::sim
