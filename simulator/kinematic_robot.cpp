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
  max_effort_ = Eigen::VectorXd(n);
  effort_ = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& j = k.description().joint(k.joint_names()[static_cast<std::size_t>(i)]);
    lower_[i] = j.lower;
    upper_[i] = j.upper;
    max_speed_[i] = speed_[i] = j.velocity;
    max_effort_[i] = j.effort;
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

void JointServos::step(double dt, const JointLoads& loads) {
  overloaded_.clear();
  for (Eigen::Index i = 0; i < q_.size(); ++i) {
    const double g = loads.gravity[i], inertia = std::max(loads.inertia[i], 1e-6);
    if (std::abs(g) > max_effort_[i]) {
      // The motor gives all it has and the load wins: the joint sinks.
      overloaded_.push_back(static_cast<int>(i));
      effort_[i] = std::copysign(max_effort_[i], -g);
      qd_[i] += (g + effort_[i]) / inertia * dt;
      qd_[i] = std::clamp(qd_[i], -max_speed_[i], max_speed_[i]);
      const double q = std::clamp(q_[i] + qd_[i] * dt, lower_[i], upper_[i]);
      if (q == lower_[i] || q == upper_[i]) qd_[i] = 0;  // resting on its stop
      q_[i] = q;
      continue;
    }
    // What the effort leaves over after holding the load sets the
    // acceleration, both ways; the speed toward the target is what still
    // lets the joint stop on it.
    const double accel = (max_effort_[i] - std::abs(g)) / inertia;
    const double error = target_[i] - q_[i];
    const double stoppable = std::sqrt(2 * accel * std::abs(error));
    const double wanted = std::copysign(std::min({speed_[i], stoppable, std::abs(error) / dt}), error);
    const double v = qd_[i] + std::clamp(wanted - qd_[i], -accel * dt, accel * dt);
    double step = v * dt;
    // Never past the target within a step.
    if ((error >= 0 && step > error) || (error <= 0 && step < error)) step = error;
    q_[i] += step;
    const double previous = qd_[i];
    qd_[i] = step / dt;
    effort_[i] = -g + inertia * (qd_[i] - previous) / dt;
  }
}

LoadModel::LoadModel(const robot::Kinematics& k) : kinematics_(k) {
  const auto& links = k.link_names();
  const auto& d = k.description();
  mass_.assign(links.size(), 0.0);
  radius_.assign(links.size(), 0.0);
  centre_.assign(links.size(), Eigen::Vector3d::Zero());
  for (const auto& j : d.joints) {
    const int c = k.link_index(j.child);
    mass_[static_cast<std::size_t>(c)] = j.mass;
    // The centre of the link's shapes, weighted by their volumes.
    double volume = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& shape : j.shapes) {
      const double* e = shape.size;
      double v = 0, r = 0;
      switch (shape.kind) {
        case robot::Shape::Kind::kBox: v = e[0] * e[1] * e[2]; r = std::max({e[0], e[1], e[2]}) / 2; break;
        case robot::Shape::Kind::kCylinder: v = M_PI * e[0] * e[0] * e[2]; r = std::max(e[0], e[2] / 2); break;
        case robot::Shape::Kind::kSphere: v = 4.0 / 3.0 * M_PI * e[0] * e[0] * e[0]; r = e[0]; break;
      }
      volume += v;
      sum += v * Eigen::Vector3d(shape.xyz[0], shape.xyz[1], shape.xyz[2]);
      radius_[static_cast<std::size_t>(c)] = std::max(radius_[static_cast<std::size_t>(c)], r);
    }
    if (volume > 0) centre_[static_cast<std::size_t>(c)] = sum / volume;
  }
  for (const auto& name : k.joint_names()) {
    const auto& j = d.joint(name);
    const int c = k.link_index(j.child);
    child_.push_back(c);
    prismatic_.push_back(j.type == robot::Joint::Type::kPrismatic);
    std::vector<bool> moves(links.size(), false);
    for (std::size_t l = 0; l < links.size(); ++l) moves[l] = k.carries(c, static_cast<int>(l));
    moves_.push_back(std::move(moves));
  }
}

JointLoads LoadModel::loads(const Eigen::VectorXd& q, const Payload& payload) const {
  const auto poses = kinematics_.link_poses(q);
  const auto n = static_cast<Eigen::Index>(child_.size());
  JointLoads out{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  const Eigen::Vector3d g(0, 0, -9.81);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto ji = static_cast<std::size_t>(i);
    const Eigen::Isometry3d& joint = poses[static_cast<std::size_t>(child_[ji])];
    const Eigen::Vector3d axis = joint.linear().col(2), origin = joint.translation();
    auto add = [&](double m, const Eigen::Vector3d& at, double radius) {
      if (prismatic_[ji]) {
        out.gravity[i] += m * g.dot(axis);
        out.inertia[i] += m;
      } else {
        const Eigen::Vector3d r = at - origin;
        out.gravity[i] += r.cross(m * g).dot(axis);
        out.inertia[i] += m * axis.cross(r).squaredNorm() + 0.4 * m * radius * radius;
      }
    };
    for (std::size_t l = 0; l < poses.size(); ++l)
      if (moves_[ji][l]) add(mass_[l], poses[l] * centre_[l], radius_[l]);
    if (payload.mass > 0 && payload.link >= 0 && moves_[ji][static_cast<std::size_t>(payload.link)])
      add(payload.mass, payload.at, 0.0);
  }
  return out;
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
