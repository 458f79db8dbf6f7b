#include "simulator/kinematic_robot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tiago::sim {

DiffDrive::DiffDrive(const robot::Base& base, Pose2 start) : base_(base), pose_(start) {}

std::optional<std::string> DiffDrive::command(double left, double right) {
  if (!std::isfinite(left) || !std::isfinite(right))
    return fmt::format("wheel speeds must be finite, got left {} right {}", left, right);
  target_left_ = std::clamp(left, -base_.max_wheel_speed, base_.max_wheel_speed);
  target_right_ = std::clamp(right, -base_.max_wheel_speed, base_.max_wheel_speed);
  return std::nullopt;
}

void DiffDrive::step(double dt) {
  const double dv = base_.max_wheel_acceleration * dt;
  left_ += std::clamp(target_left_ - left_, -dv, dv);
  right_ += std::clamp(target_right_ - right_, -dv, dv);
  const double v = linear_velocity(), w = angular_velocity();
  // Exact integration of a constant-twist arc over the step.
  const double th = pose_.yaw;
  if (std::abs(w) < 1e-9) {
    pose_.x += v * dt * std::cos(th);
    pose_.y += v * dt * std::sin(th);
  } else {
    pose_.x += v / w * (std::sin(th + w * dt) - std::sin(th));
    pose_.y -= v / w * (std::cos(th + w * dt) - std::cos(th));
  }
  pose_.yaw = std::remainder(th + w * dt, 2 * M_PI);
  distance_ += std::abs(v) * dt;
}

void DiffDrive::halt() {
  left_ = right_ = target_left_ = target_right_ = 0;
}

double DiffDrive::linear_velocity() const { return base_.wheel_radius * (left_ + right_) / 2; }
double DiffDrive::angular_velocity() const { return base_.wheel_radius * (right_ - left_) / base_.wheel_separation; }

JointServos::JointServos(const robot::Kinematics& k) : kinematics_(k) {
  const auto n = static_cast<Eigen::Index>(k.joint_names().size());
  q_ = k.neutral();
  qd_ = Eigen::VectorXd::Zero(n);
  target_ = q_;
  speed_ = Eigen::VectorXd(n);
  lower_ = Eigen::VectorXd(n);
  upper_ = Eigen::VectorXd(n);
  max_speed_ = Eigen::VectorXd(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& j = k.description().joint(k.joint_names()[static_cast<std::size_t>(i)]);
    lower_[i] = j.lower;
    upper_[i] = j.upper;
    max_speed_[i] = speed_[i] = j.velocity;
  }
}

std::optional<std::string> JointServos::command(const std::vector<std::string>& names,
                                                const std::vector<double>& positions,
                                                const std::vector<double>& max_velocity) {
  if (names.size() != positions.size())
    return fmt::format("{} joint names but {} positions", names.size(), positions.size());
  if (!max_velocity.empty() && max_velocity.size() != names.size())
    return fmt::format("{} joint names but {} max velocities", names.size(), max_velocity.size());
  std::vector<std::pair<int, double>> accepted;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const int idx = kinematics_.joint_index(names[i]);
    if (idx < 0) return fmt::format("unknown joint '{}'", names[i]);
    if (!std::isfinite(positions[i])) return fmt::format("{}: target {} is not finite", names[i], positions[i]);
    // A target outside the range is a broken plan, not something to clamp.
    if (positions[i] < lower_[idx] - 1e-9 || positions[i] > upper_[idx] + 1e-9)
      return fmt::format("{}: target {} outside [{}, {}]", names[i], positions[i], lower_[idx], upper_[idx]);
    if (!max_velocity.empty() && !(max_velocity[i] > 0 && std::isfinite(max_velocity[i])))
      return fmt::format("{}: max velocity {} must be positive and finite", names[i], max_velocity[i]);
    accepted.emplace_back(idx, positions[i]);
  }
  for (std::size_t i = 0; i < accepted.size(); ++i) {
    const auto [idx, pos] = accepted[i];
    target_[idx] = std::clamp(pos, lower_[idx], upper_[idx]);
    speed_[idx] = max_velocity.empty() ? max_speed_[idx] : std::min(max_velocity[i], max_speed_[idx]);
  }
  return std::nullopt;
}

void JointServos::step(double dt) {
  for (Eigen::Index i = 0; i < q_.size(); ++i) {
    const double step = std::clamp(target_[i] - q_[i], -speed_[i] * dt, speed_[i] * dt);
    q_[i] += step;
    qd_[i] = step / dt;
  }
}

void JointServos::hold(int i, double position) {
  if (q_[i] != position) qd_[i] = 0;
  q_[i] = position;
}

void JointServos::set_positions(const Eigen::VectorXd& q) {
  q_ = q;
  target_ = q;
  qd_.setZero();
}

}  // namespace tiago::sim
