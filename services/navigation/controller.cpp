#include "services/navigation/controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tiago::navigation {

double wrap_angle(double a) { return std::remainder(a, 2 * M_PI); }

namespace {

/// The wheel speed of a turn in place that can still stop within `angle`
/// (rad) of rotation at 80 % of the wheels' acceleration limit: without it
/// a turn overshoots by about as much as the acceleration limit delays
/// the braking.
double stoppable_turn_speed(double angle, const FollowerConfig& c) {
  const double k = 2 * c.wheel_radius / c.wheel_separation;  // robot rad/s per wheel rad/s
  return std::sqrt(2 * 0.8 * c.max_wheel_acceleration * std::abs(angle) / k);
}

/// Wheel speed at which to pass a corner that turns the path by `turn`
/// rad: a corner sharp enough to turn in place is taken at a crawl.
double corner_speed(double turn, const FollowerConfig& c) {
  if (turn > c.turn_in_place_above) return c.min_drive_speed;
  return std::max(c.min_drive_speed, c.controller.max_wheel_speed * std::cos(turn));
}

/// The path's heading change over `window` m of it centred on its vertex
/// `i`, rad in [0, pi]: a turn that a planned path makes in several small
/// corners, none sharp alone, counts whole.
double turn_near(const std::vector<Eigen::Vector2d>& path, const std::vector<double>& along, std::size_t i,
                 double window) {
  auto direction_at = [&](double s) -> Eigen::Vector2d {
    std::size_t k = 0;
    while (k + 2 < path.size() && along[k + 1] <= s) ++k;
    // The nearest segment of some length, forwards from k, then backwards.
    for (std::size_t j = k; j + 1 < path.size(); ++j)
      if ((path[j + 1] - path[j]).norm() > 1e-9) return (path[j + 1] - path[j]).normalized();
    for (std::size_t j = k; j-- > 0;)
      if ((path[j + 1] - path[j]).norm() > 1e-9) return (path[j + 1] - path[j]).normalized();
    return Eigen::Vector2d::UnitX();
  };
  const Eigen::Vector2d in = direction_at(std::max(0.0, along[i] - window / 2 - 1e-9));
  const Eigen::Vector2d out = direction_at(std::min(along.back(), along[i] + window / 2));
  return std::acos(std::clamp(in.dot(out), -1.0, 1.0));
}

/// Wheel speed at which the robot can follow an arc that turns by `turn`
/// rad over `length` m (radius R): the outer wheel, faster by the turn,
/// stays within the limit, and the wheels' speed difference that the turn
/// needs (w sep / R at wheel speed w) builds up, at 80 % of the
/// acceleration limit on each wheel, within corner_reached of travel.
double arc_speed(double turn, double length, const FollowerConfig& c) {
  const double radius = length / std::max(turn, 1e-6);
  const double outer = c.controller.max_wheel_speed / (1 + c.wheel_separation / (2 * radius));
  const double decel = 0.8 * c.max_wheel_acceleration;
  const double build = std::sqrt(2 * decel * radius * c.corner_reached / (c.wheel_radius * c.wheel_separation));
  return std::max(c.min_drive_speed, std::min(outer, build));
}

}  // namespace

WheelSpeeds seed_control(const Pose2& pose, const Eigen::Vector2d& target, const ControllerConfig& c,
                         std::optional<double> rho_override) {
  const Eigen::Vector2d d = target - Eigen::Vector2d(pose.x, pose.y);
  const double rho = rho_override.value_or(d.norm());
  const double alpha = wrap_angle(std::atan2(d.y(), d.x()) - pose.yaw);
  const double m = c.max_wheel_speed;
  return {std::clamp(-c.p1 * alpha + c.p2 * rho, -m, m), std::clamp(c.p1 * alpha + c.p2 * rho, -m, m)};
}

WheelSpeeds turn_towards(const Pose2& pose, double heading, const FollowerConfig& c) {
  const double e = wrap_angle(heading - pose.yaw);
  double w = c.heading_gain * e;
  if (std::abs(w) < c.min_turn_speed) w = std::copysign(c.min_turn_speed, e);
  const double cap = std::min(c.controller.max_wheel_speed, std::max(c.min_turn_speed, stoppable_turn_speed(e, c)));
  w = std::clamp(w, -cap, cap);
  return {-w, w};
}

WheelSpeeds turn_on_the_spot(WheelRamp& ramp, const Pose2& pose, double heading, const FollowerConfig& c, double dt) {
  // Stopped first: the ramp gives turning the first claim on the wheels'
  // acceleration, so a turn begun while rolling would roll on for
  // centimetres (8 cm at the end of a path, in the simulator).
  const auto& now = ramp.last();
  if (std::abs(now.left + now.right) / 2 > 0.05) return ramp.apply({0, 0}, dt);
  return ramp.apply(turn_towards(pose, heading, c), dt);
}

PathFollower::PathFollower(FollowerConfig config, std::vector<Eigen::Vector2d> path,
                           std::optional<double> final_heading, double position_tolerance, WheelSpeeds start)
    : config_(config),
      path_(std::move(path)),
      final_heading_(final_heading),
      tolerance_(position_tolerance),
      ramp_(config.max_wheel_acceleration, config.controller.max_wheel_speed, start) {
  if (path_.empty()) throw std::invalid_argument("path follower: empty path");
  if (path_.size() == 1) path_.push_back(path_.front());
  along_.assign(path_.size(), 0.0);
  for (std::size_t i = 1; i < path_.size(); ++i) along_[i] = along_[i - 1] + (path_[i] - path_[i - 1]).norm();
  remaining_ = along_.back();
}

WheelSpeeds WheelRamp::apply(WheelSpeeds w, double dt, Claim first) {
  // In forward (f) and turning (d) parts a wheel changes by df -/+ dd, so
  // |df| + |dd| <= step keeps both wheels within the limit.
  const double step = max_acceleration_ * dt;
  const double df = (w.left + w.right - last_.left - last_.right) / 2;
  const double dd = (w.right - w.left - last_.right + last_.left) / 2;
  double f, d;
  if (first == Claim::kBraking && (last_.left + last_.right) * df < 0) {
    f = std::clamp(df, -step, step);
    d = std::clamp(dd, -(step - std::abs(f)), step - std::abs(f));
  } else {
    d = std::clamp(dd, -step, step);
    f = std::clamp(df, -(step - std::abs(d)), step - std::abs(d));
  }
  // Clamping towards a value within the limit only shrinks the change.
  last_ = {std::clamp(last_.left + f - d, -max_speed_, max_speed_),
           std::clamp(last_.right + f + d, -max_speed_, max_speed_)};
  return last_;
}

WheelSpeeds PathFollower::update(const Pose2& pose, double dt) {
  const Eigen::Vector2d p(pose.x, pose.y);
  if (state_ == FollowState::kDone) return limit({0, 0}, dt);
  if (state_ == FollowState::kTurning) {
    const double e = wrap_angle(*final_heading_ - pose.yaw);
    if (std::abs(e) <= config_.heading_tolerance) {
      state_ = FollowState::kDone;
      return limit({0, 0}, dt);
    }
    return turn_on_the_spot(ramp_, pose, *final_heading_, config_, dt);
  }
  // Project the robot on the path, from its current segment onwards (a
  // path that passes near itself must not make the robot jump ahead).
  double best = INFINITY, s_best = along_[segment_];
  std::size_t seg_best = segment_;
  for (std::size_t i = segment_; i + 1 < path_.size(); ++i) {
    const Eigen::Vector2d a = path_[i], ab = path_[i + 1] - path_[i];
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + u * ab - p).norm();
    if (d < best - 1e-9) {
      best = d;
      seg_best = i;
      s_best = along_[i] + u * std::sqrt(len2);
    }
    if (along_[i] - s_best > 2 * config_.lookahead) break;  // far enough down the path
  }
  segment_ = seg_best;
  cross_track_ = best;
  progress_ = s_best;
  const Eigen::Vector2d goal = path_.back();
  remaining_ = std::max(along_.back() - s_best, (goal - p).norm());
  if ((goal - p).norm() <= tolerance_) {
    state_ = final_heading_ ? FollowState::kTurning : FollowState::kDone;
    return limit({0, 0}, dt);
  }
  // The steering point: `lookahead` further along the path, but not past
  // a sharp corner until the robot is at it, so that it does not cut the
  // corner (a planned path's corners hug the obstacles it turns around).
  double s_target = std::min(along_.back(), s_best + config_.lookahead);
  for (std::size_t i = segment_ + 1; i + 1 < path_.size() && along_[i] < s_target; ++i) {
    const Eigen::Vector2d in = path_[i] - path_[i - 1], out = path_[i + 1] - path_[i];
    if (in.norm() < 1e-9 || out.norm() < 1e-9) continue;
    const double turn = std::max(std::acos(std::clamp(in.normalized().dot(out.normalized()), -1.0, 1.0)),
                                 turn_near(path_, along_, i, config_.lookahead));
    if (turn > config_.sharp_corner && (path_[i] - p).norm() > config_.corner_reached) {
      s_target = along_[i];
      break;
    }
  }
  std::size_t k = segment_;
  while (k + 2 < path_.size() && along_[k + 1] < s_target) ++k;
  const double seg_len = along_[k + 1] - along_[k];
  const double u = seg_len > 0 ? (s_target - along_[k]) / seg_len : 1.0;
  const Eigen::Vector2d target = path_[k] + std::clamp(u, 0.0, 1.0) * (path_[k + 1] - path_[k]);
  // Steering at the end of the path, braking has the first claim on the
  // wheels: there is no path beyond it to roll on along. A few centimetres
  // off the path, the heading error to the goal grows large just as the
  // robot must slow down; with steering first, the robot rolled 18 cm past
  // the end, into a cabinet. At a corner, steering keeps it (the robot
  // turns onto the next segment as it slows).
  const auto claim = s_target >= along_.back() ? WheelRamp::Claim::kBraking : WheelRamp::Claim::kTurning;
  const Eigen::Vector2d to_target = target - p;
  const double alpha = wrap_angle(std::atan2(to_target.y(), to_target.x()) - pose.yaw);
  if (std::abs(alpha) > config_.turn_in_place_above) {
    // Turn until the heading error is small enough to drive, not to zero.
    const double cap = std::min(config_.controller.max_wheel_speed,
                                stoppable_turn_speed(std::abs(alpha) - 0.5 * config_.turn_in_place_above, config_));
    const double w = std::clamp(config_.controller.p1 * alpha, -cap, cap);
    return ramp_.apply({-w, w}, dt, claim);
  }
  // rho: the distance left, so the robot keeps its speed along the path
  // and slows, as the seed's controller does, only when the end is near.
  // Two bounds on it keep the seed's mathematics usable: the forward term
  // leaves the wheels room to steer (the seed clamps each wheel alone, and
  // two saturated wheels cannot turn), and a floor keeps the last
  // centimetres from taking seconds.
  const auto& c = config_.controller;
  // The forward speed must also be able to brake before the end, and down
  // to a corner's speed before each corner ahead (slower the sharper).
  const double decel = 0.8 * config_.max_wheel_acceleration;  // wheel rad/s^2
  double brake = std::sqrt(2 * decel * remaining_ / config_.wheel_radius);
  // From the corners just passed (the robot is in their turn) to 3 m ahead.
  std::size_t first = segment_ + 1;
  while (first > 1 && along_[first - 1] > s_best - config_.lookahead / 2) --first;
  for (std::size_t i = first; i + 1 < path_.size(); ++i) {
    const double ahead = along_[i] - s_best;
    if (ahead > 3.0) break;
    const Eigen::Vector2d in = path_[i] - path_[i - 1], out = path_[i + 1] - path_[i];
    if (in.norm() < 1e-9 || out.norm() < 1e-9) continue;
    const double turn = std::acos(std::clamp(in.normalized().dot(out.normalized()), -1.0, 1.0));
    const double window = config_.lookahead;
    const double corner = std::min(ahead >= 0 ? corner_speed(turn, config_) : INFINITY,
                                   arc_speed(turn_near(path_, along_, i, window), window, config_));
    // Down to that speed where the steering point moves on (corner_reached before it).
    const double room_to_brake = std::max(0.0, ahead - config_.corner_reached);
    brake = std::min(brake, std::sqrt(corner * corner + 2 * decel * room_to_brake / config_.wheel_radius));
  }
  const double room = std::max(0.0, std::min(c.max_wheel_speed, brake) - c.p1 * std::abs(alpha)) / c.p2;
  // Near the end the distance left gives way to the braking curve: with
  // rho itself the last metre is an exponential approach with a time
  // constant of 1 / (p2 r) = 1 s, and the robot creeps for seconds.
  const double rho = std::clamp(std::max(remaining_, brake / c.p2), std::min(config_.min_drive_speed / c.p2, room), room);
  return ramp_.apply(seed_control(pose, target, c, rho), dt, claim);
}

}  // namespace tiago::navigation
