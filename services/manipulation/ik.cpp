#include "services/manipulation/ik.hpp"

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

namespace tiago::manipulation {

namespace {

using Clock = std::chrono::steady_clock;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// A draw in [0, 1) from the generator's bits: std::uniform_real_distribution
/// differs between standard libraries, and the restarts must not.
double unit_draw(std::mt19937& rng) {
  return static_cast<double>(rng()) / (static_cast<double>(std::mt19937::max()) + 1.0);
}

/// The rotation that takes `current` onto `target`, as angle times axis (base_link).
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& target, const Eigen::Matrix3d& current) {
  const Eigen::AngleAxisd aa(target * current.transpose());
  return aa.angle() * aa.axis();
}

}  // namespace

const char* to_string(IkError e) {
  switch (e) {
    case IkError::kOk: return "ok";
    case IkError::kOutOfReach: return "out of reach";
    case IkError::kNoConvergence: return "no convergence";
    case IkError::kTimeout: return "timeout";
    case IkError::kInvalid: return "invalid";
  }
  return "unknown";
}

IkSolver::IkSolver(const robot::Kinematics& kinematics, IkConfig config)
    : kinematics_(kinematics), config_(std::move(config)) {
  const auto& d = kinematics_.description();
  auto fail = [](const std::string& what) { throw std::invalid_argument("IkSolver: " + what); };

  // The frame: a link, or a frame fixed to one.
  tip_link_ = kinematics_.link_index(config_.frame);
  if (tip_link_ < 0) {
    const auto f = std::find_if(d.frames.begin(), d.frames.end(),
                                [&](const robot::Frame& f) { return f.name == config_.frame; });
    if (f == d.frames.end()) fail("no link or frame named " + config_.frame);
    tip_link_ = kinematics_.link_index(f->parent);
    tip_offset_ = robot::from_xyz_rpy(f->xyz, f->rpy);
  }

  // The joints between base_link and the frame's link, tip first.
  std::map<std::string, const robot::Joint*> by_child;
  for (const auto& j : d.joints) by_child[j.child] = &j;
  std::vector<const robot::Joint*> path;
  for (std::string link = kinematics_.link_names()[static_cast<std::size_t>(tip_link_)]; link != "base_link";) {
    const robot::Joint* j = by_child.at(link);
    path.push_back(j);
    link = j->parent;
  }
  std::set<std::string> on_path;
  for (const auto* j : path) on_path.insert(j->name);

  if (config_.joints.empty()) fail("no joints to move");
  for (const auto& name : config_.joints) {
    const int qi = kinematics_.joint_index(name);
    if (qi < 0) fail("no moving joint named " + name);
    if (!on_path.count(name)) fail(name + " does not move " + config_.frame);
    const auto& j = d.joint(name);
    chain_.push_back({qi, kinematics_.link_index(j.child), j.type == robot::Joint::Type::kPrismatic, j.lower, j.upper});
  }
  if (config_.position_tolerance_m <= 0 || config_.orientation_tolerance_rad <= 0 ||
      config_.orientation_weight_m <= 0 || config_.min_damping <= 0 || config_.max_step_rad <= 0 ||
      config_.posture_gain < 0 || config_.max_iterations <= 0 || config_.max_attempts <= 0 ||
      config_.stall_iterations <= 0 || config_.stall_ratio <= 0 || config_.timeout_s < 0)
    fail("tolerances, weights, steps and budgets must be positive");

  // The reach bound: by the triangle inequality the frame is no further
  // from the child link of the chain's first joint (at the seed) than the
  // lengths of the joint offsets below it, plus how far prismatic joints
  // slide. The first joint is the one of the chain nearest base_link.
  std::size_t root = path.size();
  for (std::size_t i = 0; i < path.size(); ++i)
    if (std::find(config_.joints.begin(), config_.joints.end(), path[i]->name) != config_.joints.end()) root = i;
  reach_m_ = tip_offset_.translation().norm();
  for (std::size_t i = 0; i < root; ++i) {
    const auto& j = *path[i];
    reach_m_ += Eigen::Vector3d(j.xyz[0], j.xyz[1], j.xyz[2]).norm();
    if (j.type == robot::Joint::Type::kPrismatic) reach_m_ += std::max(std::abs(j.lower), std::abs(j.upper));
  }
  const auto& first = *path[root];
  if (first.type == robot::Joint::Type::kPrismatic) reach_m_ += first.upper - first.lower;
  reach_link_ = kinematics_.link_index(first.child);

  // The posture preference: the middle of each range, then the named pose.
  preferred_ = kinematics_.neutral();
  for (const auto& c : chain_) preferred_[c.q_index] = 0.5 * (c.lower + c.upper);
  if (!config_.preferred_pose.empty()) {
    if (!d.poses.count(config_.preferred_pose)) fail("no named pose " + config_.preferred_pose);
    preferred_ = kinematics_.with_pose(config_.preferred_pose, preferred_);
  }
}

Eigen::Isometry3d IkSolver::frame_pose(const Eigen::VectorXd& q) const {
  return kinematics_.link_poses(q)[static_cast<std::size_t>(tip_link_)] * tip_offset_;
}

bool IkSolver::within_limits(const Eigen::VectorXd& q, double slack) const {
  for (const auto& c : chain_)
    if (!(q[c.q_index] >= c.lower - slack && q[c.q_index] <= c.upper + slack)) return false;
  return true;
}

Eigen::VectorXd IkSolver::random_configuration(std::mt19937& rng, Eigen::VectorXd base) const {
  for (const auto& c : chain_) base[c.q_index] = c.lower + (c.upper - c.lower) * unit_draw(rng);
  return base;
}

std::optional<IkResult> IkSolver::refuse(const Eigen::Isometry3d& target, const Eigen::VectorXd& q) const {
  IkResult result;
  result.q = q;
  const auto n_q = static_cast<Eigen::Index>(kinematics_.joint_names().size());
  if (q.size() != n_q) {
    result.error = IkError::kInvalid;
    result.message = fmt::format("seed has {} joint positions, the robot {}", q.size(), n_q);
    return result;
  }
  if (!target.matrix().allFinite() || !q.allFinite()) {
    result.error = IkError::kInvalid;
    result.message = "target or seed is not finite";
    return result;
  }
  Eigen::VectorXd clamped = q;
  for (const auto& c : chain_) clamped[c.q_index] = std::clamp(clamped[c.q_index], c.lower, c.upper);
  const auto poses = kinematics_.link_poses(clamped);
  const double distance = (target.translation() - poses[static_cast<std::size_t>(reach_link_)].translation()).norm();
  if (distance <= reach_m_) return std::nullopt;
  result.q = clamped;
  result.error = IkError::kOutOfReach;
  result.position_error_m = distance - reach_m_;
  result.message = fmt::format("target {:.3f} m from {}, which reaches at most {:.3f} m", distance,
                               kinematics_.link_names()[static_cast<std::size_t>(reach_link_)], reach_m_);
  return result;
}

void IkSolver::jacobian(const std::vector<Eigen::Isometry3d>& poses, const Eigen::Vector3d& p,
                        Eigen::MatrixXd& J) const {
  const bool pose = J.rows() == 6;
  const double w = config_.orientation_weight_m;
  for (int k = 0; k < static_cast<int>(chain_.size()); ++k) {
    const auto& c = chain_[static_cast<std::size_t>(k)];
    const Eigen::Isometry3d& link = poses[static_cast<std::size_t>(c.link_index)];
    const Eigen::Vector3d axis = link.linear().col(2);
    if (c.prismatic) {
      J.col(k).head<3>() = axis;
      if (pose) J.col(k).tail<3>().setZero();
    } else {
      J.col(k).head<3>() = axis.cross(p - link.translation());
      if (pose) J.col(k).tail<3>() = w * axis;
    }
  }
}

const Eigen::VectorXd& IkSolver::step(const Eigen::MatrixXd& J, const Eigen::VectorXd& e, const Eigen::VectorXd& q,
                                      double lambda, Work& work) const {
  // Damped least squares with Sugihara's damping (the error itself, so
  // that steps are Gauss-Newton near a solution and short far from one).
  // Joints a step would push through a limit are stopped there and the
  // step is solved again for the others (an active set).
  const int n = static_cast<int>(chain_.size());
  auto& [Jf, H, dq, posture] = work;
  for (int k = 0; k < n; ++k) {
    const auto& c = chain_[static_cast<std::size_t>(k)];
    posture[k] = config_.posture_gain * (preferred_[c.q_index] - q[c.q_index]);
  }
  Eigen::VectorXd residual = e;
  std::vector<char> stopped(static_cast<std::size_t>(n), 0);
  Eigen::VectorXd fixed_step = Eigen::VectorXd::Zero(n);
  for (int pass = 0; pass <= n; ++pass) {
    Jf = J;
    for (int k = 0; k < n; ++k)
      if (stopped[static_cast<std::size_t>(k)]) Jf.col(k).setZero();
    H.noalias() = Jf.transpose() * Jf;
    H.diagonal().array() += lambda;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    dq = ldlt.solve(Jf.transpose() * residual);
    // The posture pull, projected off what the (damped) task step controls.
    Eigen::VectorXd pull = posture;
    for (int k = 0; k < n; ++k)
      if (stopped[static_cast<std::size_t>(k)]) pull[k] = 0;
    pull -= ldlt.solve(Jf.transpose() * (Jf * pull));
    dq += pull;
    for (int k = 0; k < n; ++k)
      if (stopped[static_cast<std::size_t>(k)]) dq[k] = fixed_step[k];

    bool changed = false;
    for (int k = 0; k < n; ++k) {
      const auto& c = chain_[static_cast<std::size_t>(k)];
      if (stopped[static_cast<std::size_t>(k)]) continue;
      const double v = q[c.q_index] + dq[k];
      if (v >= c.lower && v <= c.upper) continue;
      stopped[static_cast<std::size_t>(k)] = 1;
      fixed_step[k] = std::clamp(v, c.lower, c.upper) - q[c.q_index];
      residual -= J.col(k) * fixed_step[k];
      changed = true;
    }
    if (!changed) break;
  }
  // Shorter steps where the linearisation is poor; scaling keeps every
  // joint between its start and its target, so within its limits.
  const double largest = dq.cwiseAbs().maxCoeff();
  if (largest > config_.max_step_rad) dq *= config_.max_step_rad / largest;
  return dq;
}

IkResult IkSolver::solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, IkGoal goal) const {
  const auto t0 = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  if (auto refused = refuse(target, seed)) {
    if (refused->error == IkError::kOutOfReach) refused->seconds = elapsed();
    return *refused;
  }
  IkResult result;
  const int n = static_cast<int>(chain_.size());
  const int m = goal == IkGoal::kPose ? 6 : 3;
  const double w = config_.orientation_weight_m;
  Eigen::VectorXd q = seed;
  for (const auto& c : chain_) q[c.q_index] = std::clamp(q[c.q_index], c.lower, c.upper);
  result.q = seed;

  std::mt19937 rng(config_.seed);
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd J(m, n);
  Eigen::VectorXd e(m);
  Work work{Eigen::MatrixXd(m, n), Eigen::MatrixXd(n, n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  std::vector<double> history;
  history.reserve(static_cast<std::size_t>(config_.max_iterations) + 1);
  bool timed_out = false;

  // The seed, then random restarts: each iterates until it converges,
  // stalls, or spends its iterations.
  for (int attempt = 0; attempt < config_.max_attempts && !timed_out; ++attempt) {
    if (attempt > 0) q = random_configuration(rng, q);
    ++result.attempts;
    history.clear();
    for (int it = 0;; ++it) {
      // Error at q, in base_link.
      const auto poses = kinematics_.link_poses(q);
      const Eigen::Isometry3d tip = poses[static_cast<std::size_t>(tip_link_)] * tip_offset_;
      const Eigen::Vector3d p = tip.translation();
      const Eigen::Vector3d ep = target.translation() - p;
      Eigen::Vector3d eo = Eigen::Vector3d::Zero();
      e.head<3>() = ep;
      if (m == 6) {
        eo = rotation_error(target.linear(), tip.linear());
        e.tail<3>() = w * eo;
      }
      const double cost = 0.5 * e.squaredNorm();
      if (cost < best_cost) {
        best_cost = cost;
        result.q = q;
        result.position_error_m = ep.norm();
        result.orientation_error_rad = eo.norm();
      }
      if (ep.norm() <= config_.position_tolerance_m && eo.norm() <= config_.orientation_tolerance_rad) {
        result.q = q;
        result.position_error_m = ep.norm();
        result.orientation_error_rad = eo.norm();
        result.success = true;
        result.seconds = elapsed();
        return result;
      }
      history.push_back(cost);
      if (it >= config_.max_iterations) break;
      const auto s = static_cast<std::size_t>(config_.stall_iterations);
      if (history.size() > s && cost > config_.stall_ratio * history[history.size() - 1 - s]) break;
      if (config_.timeout_s > 0 && elapsed() > config_.timeout_s) {
        timed_out = true;
        break;
      }
      ++result.iterations;
      jacobian(poses, p, J);
      const Eigen::VectorXd& dq = step(J, e, q, cost + config_.min_damping, work);
      for (int k = 0; k < n; ++k) {
        const auto& c = chain_[static_cast<std::size_t>(k)];
        q[c.q_index] = std::clamp(q[c.q_index] + dq[k], c.lower, c.upper);
      }
    }
  }

  result.seconds = elapsed();
  result.error = timed_out ? IkError::kTimeout : IkError::kNoConvergence;
  result.message = fmt::format("{} after {} iterations in {} attempts: closest {:.4f} m, {:.4f} rad from the target",
                               timed_out ? "time budget spent" : "iteration budget spent", result.iterations,
                               result.attempts, result.position_error_m, result.orientation_error_rad);
  return result;
}

GraspTargets jar_grasp(const Eigen::Vector3d& jar_centre, const JarGraspConfig& config) {
  if (!jar_centre.allFinite() || !config.approach_from.allFinite() || !std::isfinite(config.pre_grasp_distance_m))
    throw std::invalid_argument("jar_grasp: jar centre, approach origin and pre-grasp distance must be finite");
  if (!(std::abs(config.pitch_rad) < M_PI / 2))
    throw std::invalid_argument(fmt::format("jar_grasp: pitch {} rad is not within (-pi/2, pi/2)", config.pitch_rad));
  const Eigen::Vector2d horizontal = jar_centre.head<2>() - config.approach_from;
  if (horizontal.norm() < 0.01)
    throw std::invalid_argument("jar_grasp: the jar is above the approach origin, no horizontal approach");
  GraspTargets t;
  const Eigen::Vector3d level = Eigen::Vector3d(horizontal.x(), horizontal.y(), 0).normalized();
  const double c = std::cos(config.pitch_rad), s = std::sin(config.pitch_rad);
  t.approach = c * level - s * Eigen::Vector3d::UnitZ();
  Eigen::Matrix3d R;
  R.col(0) = t.approach;
  R.col(2) = s * level + c * Eigen::Vector3d::UnitZ();
  R.col(1) = R.col(2).cross(R.col(0));
  t.grasp.linear() = R;
  t.grasp.translation() = jar_centre;
  t.pre_grasp = t.grasp;
  t.pre_grasp.translation() -= config.pre_grasp_distance_m * t.approach;
  return t;
}

}  // namespace tiago::manipulation
