#include "services/manipulation/task.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace tiago::manipulation {

const char* to_string(TaskError e) {
  switch (e) {
    case TaskError::kOk: return "ok";
    case TaskError::kUnreachable: return "unreachable";
    case TaskError::kGraspFailed: return "grasp failed";
    case TaskError::kDropped: return "dropped";
    case TaskError::kTimeout: return "timeout";
    case TaskError::kUnknownPose: return "unknown pose";
    case TaskError::kInvalid: return "invalid";
  }
  return "?";
}

namespace {

/// The joints a move commands and checks: all but the fingers (the gripper
/// steps drive those).
std::vector<Eigen::Index> arm_joints(const robot::Kinematics& k) {
  const auto& fingers = k.description().gripper.finger_joints;
  const std::set<std::string> skip(fingers.begin(), fingers.end());
  std::vector<Eigen::Index> out;
  for (std::size_t i = 0; i < k.joint_names().size(); ++i)
    if (!skip.count(k.joint_names()[i])) out.push_back(static_cast<Eigen::Index>(i));
  return out;
}

Step move(std::string name, Eigen::VectorXd target, double scale) {
  Step s;
  s.kind = Step::Kind::kMove;
  s.name = std::move(name);
  s.target = std::move(target);
  s.scale = scale;
  return s;
}

Step gripper(std::string name, double position, double duration) {
  Step s;
  s.kind = Step::Kind::kGripper;
  s.name = std::move(name);
  s.gripper_position = position;
  s.duration = duration;
  return s;
}

Step check(Step::Kind kind, std::string name) {
  Step s;
  s.kind = kind;
  s.name = std::move(name);
  return s;
}

}  // namespace

Task::Task(std::vector<Step> steps, const robot::Kinematics& kinematics, TaskConfig config)
    : steps_(std::move(steps)), config_(config) {
  const auto n = static_cast<Eigen::Index>(kinematics.joint_names().size());
  speed_limits_ = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i : arm_joints(kinematics))
    speed_limits_[i] = kinematics.description().joint(kinematics.joint_names()[static_cast<std::size_t>(i)]).velocity;
}

void Task::fail(TaskError e, std::string message) {
  error_ = e;
  message_ = std::move(message);
}

std::string Task::phase() const { return done() ? "" : steps_[index_].name; }
double Task::progress() const {
  return steps_.empty() ? 1.0 : static_cast<double>(std::min(index_, steps_.size())) / steps_.size();
}

ArmCommand Task::update(const ArmState& s, double t) {
  ArmCommand cmd;
  while (!done()) {
    const Step& step = steps_[index_];
    const bool first = !started_;
    if (first) {
      started_ = true;
      step_start_ = t;
    }
    const double elapsed = t - step_start_;
    bool next = false;
    const double held = std::min(s.left_force, s.right_force);
    const bool closed = s.left_finger < config_.closed_below && s.right_finger < config_.closed_below;
    switch (step.kind) {
      case Step::Kind::kMove: {
        double worst = 0;  // the largest joint error, over the joints a move drives
        for (Eigen::Index i = 0; i < step.target.size(); ++i)
          if (speed_limits_[i] > 0) worst = std::max(worst, std::abs(step.target[i] - s.q[i]));
        if (first) {
          // Each joint's speed such that all arrive together, the slowest
          // at `scale` of its limit (the seed's arm control waited for all).
          double duration = 0;
          for (Eigen::Index i = 0; i < step.target.size(); ++i)
            if (speed_limits_[i] > 0)
              duration = std::max(duration, std::abs(step.target[i] - s.q[i]) / (step.scale * speed_limits_[i]));
          Eigen::VectorXd v = speed_limits_ * step.scale;
          if (duration > 0)
            for (Eigen::Index i = 0; i < v.size(); ++i)
              if (speed_limits_[i] > 0) v[i] = std::max(1e-3, std::abs(step.target[i] - s.q[i]) / duration);
          cmd.joints = step.target;
          cmd.velocities = v;
        }
        if (worst <= config_.joint_tolerance) next = true;
        else if (elapsed > config_.move_timeout)
          fail(TaskError::kTimeout, fmt::format("{}: joints {:.3f} from their targets after {:.0f} s", step.name,
                                                worst, config_.move_timeout));
        break;
      }
      case Step::Kind::kGripper:
        if (first) {
          cmd.gripper_position = step.gripper_position;
          cmd.gripper_force = config_.grasp_force;
        }
        next = elapsed >= step.duration;
        break;
      case Step::Kind::kCheckGrasp:
        if (held >= config_.force_threshold && !closed) next = true;
        else
          fail(TaskError::kGraspFailed,
               fmt::format("the fingers press {:.1f} N and {:.1f} N (at least {:.1f} N each needed){}", s.left_force,
                           s.right_force, config_.force_threshold, closed ? ", and closed on nothing" : ""));
        break;
      case Step::Kind::kCheckHeld:
        if (held >= config_.force_threshold && !closed) next = true;
        else
          fail(TaskError::kDropped,
               fmt::format("lost the grip: {:.1f} N and {:.1f} N after the lift", s.left_force, s.right_force));
        break;
    }
    if (!next) break;
    ++index_;
    started_ = false;
    if (cmd.joints || cmd.gripper_position) break;  // one new command a tick; the next step starts next tick
  }
  return cmd;
}

Plan plan_named_pose(const robot::Kinematics& k, const std::string& pose, const Eigen::VectorXd& start,
                     const TaskConfig& c) {
  Plan p;
  try {
    p.steps.push_back(move(pose, k.with_pose(pose, start), c.speed_scale));
  } catch (const std::out_of_range&) {
    p.error = TaskError::kUnknownPose;
    p.message = fmt::format("no pose '{}' in the robot description", pose);
  }
  return p;
}

namespace {

/// Solves `target` from `seed` into `q`; false with the plan's error set.
bool solve(const IkSolver& ik, const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, IkGoal goal,
           const std::string& what, Eigen::VectorXd& q, Plan& plan) {
  const auto r = ik.solve(target, seed, goal);
  if (r.success) {
    q = r.q;
    return true;
  }
  plan.error = TaskError::kUnreachable;
  plan.message = fmt::format("{} at ({:.3f}, {:.3f}, {:.3f}) in base_link: {}", what, target.translation().x(),
                             target.translation().y(), target.translation().z(), r.message);
  plan.steps.clear();
  return false;
}

}  // namespace

Plan plan_reach(const IkSolver& ik, const Eigen::Vector3d& target, const Eigen::VectorXd& start, const TaskConfig& c) {
  Plan p;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = target;
  Eigen::VectorXd q;
  if (solve(ik, T, start, IkGoal::kPosition, "reach", q, p)) p.steps.push_back(move("reach", q, c.speed_scale));
  return p;
}

Plan plan_grasp(const IkSolver& ik, const Eigen::Vector3d& jar_centre, const Eigen::VectorXd& start,
                const TaskConfig& c) {
  Plan p;
  JarGraspConfig g;
  g.pre_grasp_distance_m = c.pre_grasp_distance;
  const auto targets = jar_grasp(jar_centre, g);
  Eigen::Isometry3d lifted = targets.grasp;
  lifted.translation().z() += c.lift;
  Eigen::VectorXd pre, at, up;
  if (!solve(ik, targets.pre_grasp, start, IkGoal::kPose, "the pre-grasp pose", pre, p) ||
      !solve(ik, targets.grasp, pre, IkGoal::kPose, "the grasp pose", at, p) ||
      !solve(ik, lifted, at, IkGoal::kPose, "the lift", up, p))
    return p;
  p.steps = {gripper("open", c.open_position, 0.5),
             move("pre-grasp", pre, c.speed_scale),
             move("approach", at, c.slow_scale),
             gripper("close", 0.0, c.close_time),
             check(Step::Kind::kCheckGrasp, "check the grasp"),
             move("lift", up, c.slow_scale),
             check(Step::Kind::kCheckHeld, "check the jar is held")};
  return p;
}

Plan plan_place(const IkSolver& ik, const Eigen::Vector3d& surface_point, double held_jar_centre_height,
                const Eigen::VectorXd& start, const TaskConfig& c) {
  Plan p;
  JarGraspConfig g;
  g.pre_grasp_distance_m = c.pre_grasp_distance;
  const auto targets =
      jar_grasp(surface_point + Eigen::Vector3d(0, 0, held_jar_centre_height + c.place_above), g);
  Eigen::Isometry3d above = targets.grasp;
  above.translation().z() += c.lift;
  Eigen::VectorXd over, down, back;
  if (!solve(ik, above, start, IkGoal::kPose, "above the place", over, p) ||
      !solve(ik, targets.grasp, over, IkGoal::kPose, "the place", down, p) ||
      !solve(ik, targets.pre_grasp, down, IkGoal::kPose, "the retreat", back, p))
    return p;
  p.steps = {move("above the place", over, c.speed_scale),
             move("lower", down, c.slow_scale),
             gripper("open", c.open_position, 0.5),
             move("retreat", back, c.slow_scale)};
  return p;
}

Plan plan_release(const TaskConfig& c) {
  Plan p;
  p.steps = {gripper("open", c.open_position, 0.5)};
  return p;
}

}  // namespace tiago::manipulation
