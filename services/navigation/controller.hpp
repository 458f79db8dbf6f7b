#pragma once
/// @file
/// The course project's proportional controller, with the same mathematics
/// (the seed report, "Navigation"): from the pose (GPS and compass) to a
/// target point, rho is the distance and alpha the heading error in
/// [-pi, pi]; the wheel speeds are
///     v_left  = -p1 * alpha + p2 * rho,
///     v_right = +p1 * alpha + p2 * rho,
/// clamped to the wheel limit. On top of it, a path follower that steers at
/// a point `lookahead` ahead on the path (so it does not stop at each
/// waypoint), uses the distance left along the path as rho (so it slows only
/// near the end), turns in place when the heading error is large, limits
/// the wheels' acceleration, and at the end turns to a final heading.
/// Knows nothing of DDS.

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace tiago::navigation {

struct Pose2 {
  double x{0}, y{0}, yaw{0};  ///< m, m, rad
};

struct WheelSpeeds {
  double left{0}, right{0};  ///< rad/s
};

struct ControllerConfig {
  double p1{4.0};                   ///< rad/s of wheel speed per rad of heading error
  double p2{2.0};                   ///< rad/s of wheel speed per m of distance
  double max_wheel_speed{6.28};     ///< rad/s (the seed's clamp; the robot's limit is 10.15)
  double arrive_distance{0.03};     ///< m: the target is reached
};

/// Normalises an angle to [-pi, pi].
double wrap_angle(double a);

/// The seed's controller towards `target`; `rho` replaces the distance to
/// the target when given (the path follower passes the distance left).
WheelSpeeds seed_control(const Pose2& pose, const Eigen::Vector2d& target, const ControllerConfig& c,
                         std::optional<double> rho = std::nullopt);

struct FollowerConfig {
  /// The seed's law with a stiffer distance gain and the robot's own wheel
  /// limit: with p2 = 2 and 6.28 rad/s the robot slows from 3 m before
  /// the end of every path, and creeps for seconds over the last 30 cm.
  ControllerConfig controller{4.0, 10.0, 10.15, 0.03};
  double lookahead{0.35};            ///< m along the path to the steering point
  double sharp_corner{0.35};         ///< rad: the steering point waits at corners sharper than this
  double corner_reached{0.08};       ///< m from such a corner at which the robot may turn
  double turn_in_place_above{0.9};   ///< rad of heading error above which the robot only turns
  double max_wheel_acceleration{5.0};  ///< rad/s^2 (the robot's limit is 5.08)
  double heading_tolerance{0.035};   ///< rad (2 degrees) for the final turn
  double heading_gain{6.0};          ///< rad/s of wheel speed per rad, final turn
  double min_turn_speed{0.4};        ///< rad/s of wheel speed, so a small final error still closes
  double min_drive_speed{1.0};       ///< rad/s of wheel speed near the end of the path
  double wheel_radius{0.0985};       ///< m
  double wheel_separation{0.4044};   ///< m
};

/// Ramps wheel commands within an acceleration limit. Turning has the
/// first claim on the limit unless the caller gives it to braking: a
/// steering command that lags behind the forward ramp makes the robot
/// overshoot its heading, and at a corner it cuts the corner.
class WheelRamp {
 public:
  WheelRamp(double max_acceleration, double max_speed, WheelSpeeds start = {})
      : max_acceleration_(max_acceleration), max_speed_(max_speed), last_(start) {}
  /// Which part of the change comes first when both do not fit.
  enum class Claim { kTurning, kBraking };
  /// The command nearest to `w` that is reachable within `dt` seconds.
  /// kBraking gives the first claim to slowing down, when `w` is slower.
  WheelSpeeds apply(WheelSpeeds w, double dt, Claim first = Claim::kTurning);
  const WheelSpeeds& last() const { return last_; }

 private:
  double max_acceleration_, max_speed_;
  WheelSpeeds last_;
};

enum class FollowState { kDriving, kTurning, kDone };

/// Follows one path, tick by tick. The path is in the world frame; its
/// first point is where the robot starts (or near it).
class PathFollower {
 public:
  /// `start` is the wheel command in force when the follower takes over.
  PathFollower(FollowerConfig config, std::vector<Eigen::Vector2d> path, std::optional<double> final_heading,
               double position_tolerance, WheelSpeeds start = {});

  /// Wheel speeds for this tick at `pose`, `dt` seconds after the last one.
  WheelSpeeds update(const Pose2& pose, double dt);

  FollowState state() const { return state_; }
  /// Distance left along the path from the robot's projection on it, m.
  double remaining() const { return remaining_; }
  /// Distance from the robot to the path (cross-track error), m.
  double cross_track() const { return cross_track_; }
  /// How far along the path the robot's projection on it is, m.
  double progress() const { return progress_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }

 private:
  WheelSpeeds limit(WheelSpeeds w, double dt) { return ramp_.apply(w, dt); }

  FollowerConfig config_;
  std::vector<Eigen::Vector2d> path_;
  std::vector<double> along_;  ///< path length up to each vertex
  std::optional<double> final_heading_;
  double tolerance_;
  std::size_t segment_{0};     ///< the segment the robot is on (never goes back)
  FollowState state_{FollowState::kDriving};
  double remaining_{0}, cross_track_{0}, progress_{0};
  WheelRamp ramp_;
};

/// Wheel speeds that turn the robot in place towards `heading`.
WheelSpeeds turn_towards(const Pose2& pose, double heading, const FollowerConfig& c);

/// The same through `ramp`, once the robot has stopped rolling forward.
WheelSpeeds turn_on_the_spot(WheelRamp& ramp, const Pose2& pose, double heading, const FollowerConfig& c, double dt);

}  // namespace tiago::navigation
