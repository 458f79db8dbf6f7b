#include "services/manipulation/task.hpp"

#include "common/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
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

/// A slow move round a jar: at slow_scale, done within fine_tolerance.
Step slow(std::string name, Eigen::VectorXd target, const TaskConfig& c) {
  Step s = move(std::move(name), std::move(target), c.slow_scale);
  s.fine = true;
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

Step leaving(Step s, Step::Leave leave) {
  s.leave = leave;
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

std::vector<Step> Task::way_out() const {
  std::vector<Step> out;
  if (index_ >= steps_.size()) return out;
  const auto leave = [&](std::size_t i) { return steps_[i].leave; };
  if (leave(index_) == Step::Leave::kOn) {
    for (std::size_t i = index_; i < steps_.size() && leave(i) == Step::Leave::kOn; ++i) out.push_back(steps_[i]);
    return out;
  }
  if (leave(index_) != Step::Leave::kBack) return out;
  // Undone newest first: a close (begun, or done before this step) by
  // opening, a move by going back to where it started, the target of the
  // move before it; the last is the move that led into the run.
  const auto back = [&](const Step& s) { return leaving(slow("back out", s.target, config_), Step::Leave::kOn); };
  const auto open = [&] { return leaving(gripper("open", config_.open_position, 0.5), Step::Leave::kOn); };
  if (started_ && steps_[index_].kind == Step::Kind::kGripper) out.push_back(open());
  for (std::size_t i = index_; i-- > 0;) {
    const Step& s = steps_[i];
    if (s.kind == Step::Kind::kMove) out.push_back(back(s));
    else if (s.kind == Step::Kind::kGripper && leave(i) == Step::Leave::kBack) out.push_back(open());
    if (leave(i) != Step::Leave::kBack) break;
  }
  return out;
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
        if (worst <= (step.fine ? config_.fine_tolerance : config_.joint_tolerance)) next = true;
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

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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

bool unreachable(Plan& p, std::string message) {
  p.error = TaskError::kUnreachable;
  p.message = std::move(message);
  p.steps.clear();
  return false;
}

/// The joint travel of a move over the joints a move drives.
double travel(const robot::Kinematics& k, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double sum = 0;
  for (Eigen::Index i : arm_joints(k)) sum += (b[i] - a[i]) * (b[i] - a[i]);
  return std::sqrt(sum);
}

Eigen::VectorXd with_fingers(const robot::Kinematics& k, Eigen::VectorXd q, double position) {
  for (const auto& f : k.description().gripper.finger_joints) q[k.joint_index(f)] = position;
  return q;
}

/// How far the frame strays from the segment pa -> pb while the joints move
/// straight from qa to qb (both IK solutions on it, with its orientation):
/// the largest distance, at three points between, with each radian of
/// rotation counted as kFingerLever m (the fingertips' distance from the
/// grasp frame, about). Two nearby solutions of one branch stay within a
/// millimetre; a solve that restarted to another branch sweeps the hand
/// through whatever it straddles.
constexpr double kFingerLever = 0.1;  // m
double off_line(const IkSolver& ik, const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, const Eigen::Isometry3d& pa,
                const Eigen::Isometry3d& pb) {
  const Eigen::Vector3d a = pa.translation(), d = pb.translation() - a;
  double worst = 0;
  for (double s : {0.25, 0.5, 0.75}) {
    const auto f = ik.frame_pose(qa + (qb - qa) * s);
    const double t = d.squaredNorm() > 0 ? std::clamp((f.translation() - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
    const double angle = Eigen::AngleAxisd(f.linear().transpose() * pa.linear()).angle();
    worst = std::max(worst, (f.translation() - (a + d * t)).norm() + kFingerLever * angle);
  }
  return worst;
}

/// The IK solutions along the straight line from the frame at `a` to `b`
/// (the same orientation), one every `spacing` m or less, each seeded from
/// the one before, `from` (the solution at `a`) left out: moved through in
/// turn, they keep the fingers on the line, where one joint-space move
/// would bow sideways onto the jar they straddle with no room to spare.
/// A piece whose joint move strays from the line by more than `tolerance`
/// (off_line) is halved, down to spacing / 16; then the line fails, and
/// `jumped` is set (another seed may follow the line where this one fails).
bool solve_line(const IkSolver& ik, const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double spacing,
                double tolerance, const Eigen::VectorXd& from, const std::string& what,
                std::vector<Eigen::VectorXd>& out, Plan& p, bool& jumped) {
  const double length = (b.translation() - a.translation()).norm();
  const double piece = 1.0 / std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9)));
  const auto at = [&](double s) {
    Eigen::Isometry3d t = b;
    t.translation() = a.translation() + (b.translation() - a.translation()) * s;
    return t;
  };
  out.clear();
  Eigen::VectorXd q = from, next;
  double s = 0, ds = piece;
  while (s < 1 - 1e-12) {
    const double s1 = std::min(1.0, s + ds);
    if (!solve(ik, at(s1), q, IkGoal::kPose, what, next, p)) return false;
    if (const double off = off_line(ik, q, next, at(s), at(s1)); off > tolerance) {
      if (ds > piece / 16) {
        ds /= 2;
        continue;
      }
      jumped = true;
      return unreachable(p, fmt::format("{}: the arm leaves the straight line by {:.0f} mm between {:.3f} m and "
                                        "{:.3f} m along it (its IK solutions jump from one branch to another)",
                                        what, off * 1000, s * length, s1 * length));
    }
    out.push_back(next);
    q = next;
    s = s1;
    ds = piece;
  }
  return true;
}

/// The solver for the lift and the lowering onto a surface: the arm alone,
/// the torso held at its seed. The whole chain makes those vertical moves
/// with the torso (its column is the cheapest least-squares step), which
/// moves at 0.07 m/s: 4.8 s for 10 cm at slow_scale, six times a mission.
IkSolver arm_alone(const IkSolver& ik) {
  auto c = ik.config();
  const auto& d = ik.kinematics().description();
  std::erase_if(c.joints, [&](const std::string& j) { return d.joint(j).type == robot::Joint::Type::kPrismatic; });
  return IkSolver(ik.kinematics(), c);
}

/// Appends the move from `from` to `to`, straight if it touches nothing,
/// else along a planned path (one move per waypoint, all named `name`).
bool add_move(Plan& p, const robot::Kinematics& k, const std::string& name, const Eigen::VectorXd& from,
              const Eigen::VectorXd& to, double scale, const MotionChecks* checks, const ArmChecker* checker) {
  if (!checks) {
    p.steps.push_back(move(name, to, scale));
    p.cost += travel(k, from, to);
    return true;
  }
  const double step = checks->planner.max_step;
  Eigen::VectorXd a = from;
  if (const auto hit = checker->check(from)) {
    // Already within the margin of something (a jar just let go, a pose
    // reached within the joint tolerance): leave along the straight move
    // until the first configuration that touches nothing.
    const int n = std::max(1, static_cast<int>(std::ceil((to - from).cwiseAbs().maxCoeff() / step)));
    int i = 1;
    while (i <= n && !checker->free(from + (to - from) * (double(i) / n))) ++i;
    if (i > n)
      return unreachable(p, fmt::format("{}: the arm is within the margin all the way there: {}", name, describe(*hit)));
    a = from + (to - from) * (double(i) / n);
    p.steps.push_back(move(name, a, scale));
    p.cost += travel(k, from, a);
  }
  const auto straight = checker->check_motion(a, to, step, false);
  if (straight.free) {
    p.steps.push_back(move(name, to, scale));
    p.cost += travel(k, a, to);
    return true;
  }
  const auto path = plan_joint_path(*checker, a, to, checks->planner);
  if (path.error != JointPlanError::kOk)
    return unreachable(p, fmt::format("{}: on the straight move {}, and no path round it: {}: {}", name,
                                      describe(*straight.collision), to_string(path.error), path.message));
  Eigen::VectorXd prev = a;
  for (const auto& q : path.waypoints) {
    p.steps.push_back(move(name, q, scale));
    p.cost += travel(k, prev, q);
    prev = q;
  }
  p.replanned.push_back(fmt::format("{} replanned round {}: {} waypoints, {:.3f} s", name,
                                    straight.collision->obstacle, path.waypoints.size(), path.seconds));
  return true;
}

/// Whether the configurations touch nothing; the first that does, named.
std::optional<std::string> pose_collision(const ArmChecker& checker,
                                          std::initializer_list<std::pair<const char*, const Eigen::VectorXd*>> poses) {
  for (const auto& [what, q] : poses)
    if (const auto hit = checker.check(*q)) return fmt::format("{}: {}", what, describe(*hit));
  return std::nullopt;
}

/// Whether a slow straight move (kept straight, never replanned) touches nothing.
std::optional<std::string> straight_collision(const ArmChecker& checker, const char* what, const Eigen::VectorXd& a,
                                              const Eigen::VectorXd& b, double step) {
  const auto m = checker.check_motion(a, b, step, false);
  if (m.free) return std::nullopt;
  return fmt::format("{}: {}", what, describe(*m.collision));
}

/// Whether the arm at q, holding the jar just grasped, touches nothing while
/// the base backs straight up c.back_up m from where it stands (checked
/// every kBackUpStep m). A held jar within the margin of something where it
/// was lifted (a box beside it, whose faces the camera saw) leaves it, as a
/// move from within the margin does (add_move): from the first step that
/// touches nothing on, every step must touch nothing.
constexpr double kBackUpStep = 0.02;  // m
std::optional<std::string> back_up_collision(const MotionChecks& checks, const TaskConfig& c,
                                             const Eigen::VectorXd& q) {
  if (!checks.grasped || c.back_up <= 0) return std::nullopt;
  const auto& b = checks.checker.base();
  const int n = std::max(1, static_cast<int>(std::ceil(c.back_up / kBackUpStep)));
  std::optional<Collision> beside;
  bool left = false;
  for (int i = 0; i <= n; ++i) {
    const double d = c.back_up * i / n;
    const ArmChecker at(checks.checker.model(), checks.checker.scene(),
                        {b.x - d * std::cos(b.yaw), b.y - d * std::sin(b.yaw), b.yaw}, checks.grasped);
    const auto hit = at.check(q);
    if (!hit) left = true;
    else if (left)
      return fmt::format("the back-up, {:.2f} m back with the jar lifted: {}", d, describe(*hit));
    else if (!beside)
      beside = hit;
  }
  if (!left) return fmt::format("the back-up with the jar lifted: within the margin all the way: {}", describe(*beside));
  return std::nullopt;
}

/// The IK seeds to try: the start, then seeded random configurations.
std::vector<Eigen::VectorXd> ik_seeds(const IkSolver& ik, const Eigen::VectorXd& start, const MotionChecks* checks) {
  std::vector<Eigen::VectorXd> seeds{start};
  if (!checks) return seeds;
  std::mt19937 rng(checks->seed);
  for (int i = 1; i < checks->ik_candidates; ++i) seeds.push_back(ik.random_configuration(rng, start));
  return seeds;
}

/// The turns of the approach to try, in order (TaskConfig::approach_turns).
std::vector<double> approach_turns(const TaskConfig& c) {
  std::vector<double> turns{0.0};
  for (int i = 1; i <= c.approach_turns && c.approach_turn > 0; ++i) {
    turns.push_back(i * c.approach_turn);
    turns.push_back(-i * c.approach_turn);
  }
  return turns;
}

/// The grasp targets round a jar (or a held jar over its place) whose
/// centre is `centre` (base_link), the approach from base_link's origin
/// turned by `turn` rad about the jar's vertical axis.
GraspTargets turned_grasp(const Eigen::Vector3d& centre, const TaskConfig& c, double turn) {
  JarGraspConfig g;
  g.pre_grasp_distance_m = c.pre_grasp_distance;
  g.pitch_rad = c.grasp_pitch;
  g.approach_from = centre.head<2>() + Eigen::Rotation2Dd(turn) * -centre.head<2>();
  return jar_grasp(centre, g);
}

/// Why the IK seeds of a grasp or a place failed, counted by kind (the
/// text with its numbers left out), each kind with its first text: at most
/// one reason a seed, that of its last attempt (the whole chain's); a seed
/// whose IK finds no solution gives none.
class SeedFailures {
 public:
  void add(const std::string& why) {
    auto kind = text::numbers_as_hash(why);
    const auto it = std::find_if(kinds_.begin(), kinds_.end(), [&](const Kind& k) { return k.kind == kind; });
    if (it != kinds_.end()) ++it->count;
    else kinds_.push_back({std::move(kind), why, 1});
  }
  bool empty() const { return kinds_.empty(); }
  /// MANIP_UNREACHABLE with the commonest kind (the first met, of equals):
  /// "the grasp pose: gripper_link would touch ... (19 of 32 IK solutions
  /// tried)". The first seed's reason named a worktop where a box was what
  /// every other seed met (level 2, seed 1).
  Plan plan(std::size_t tried) const {
    Plan p;
    p.error = TaskError::kUnreachable;
    const auto best = std::max_element(kinds_.begin(), kinds_.end(),
                                       [](const Kind& a, const Kind& b) { return a.count < b.count; });
    p.message = best == kinds_.end()
                    ? fmt::format("no IK solution ({} IK solutions tried)", tried)
                    : fmt::format("{} ({} of {} IK solutions tried)", best->first, best->count, tried);
    return p;
  }

 private:
  struct Kind {
    std::string kind, first;
    int count{0};
  };
  std::vector<Kind> kinds_;
};

}  // namespace

Plan plan_named_pose(const robot::Kinematics& k, const std::string& pose, const Eigen::VectorXd& start,
                     const TaskConfig& c, const MotionChecks* checks) {
  const auto t0 = Clock::now();
  Plan p;
  Eigen::VectorXd target;
  try {
    target = k.with_pose(pose, start);
  } catch (const std::out_of_range&) {
    p.error = TaskError::kUnknownPose;
    p.message = fmt::format("no pose '{}' in the robot description", pose);
    return p;
  }
  // Already there, nothing moves, so nothing can be touched that is not
  // touched now (the tucked elbow by a wall is nearer it than the scene's
  // margins allow).
  if ((target - start).cwiseAbs().maxCoeff() <= c.joint_tolerance) checks = nullptr;
  if (checks) {
    if (const auto hit = checks->checker.check(target)) {
      p.error = TaskError::kUnreachable;
      p.message = fmt::format("the pose '{}': {}", pose, describe(*hit));
      return p;
    }
  }
  add_move(p, k, pose, start, target, c.speed_scale, checks, checks ? &checks->checker : nullptr);
  p.planning_seconds = since(t0);
  return p;
}

Plan plan_reach(const IkSolver& ik, const Eigen::Vector3d& target, const Eigen::VectorXd& start, const TaskConfig& c) {
  Plan p;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = target;
  Eigen::VectorXd q;
  if (solve(ik, T, start, IkGoal::kPosition, "reach", q, p)) {
    p.steps.push_back(move("reach", q, c.speed_scale));
    p.cost = travel(ik.kinematics(), start, q);
  }
  return p;
}

Plan plan_grasp(const IkSolver& ik, const Eigen::Vector3d& jar_centre, const Eigen::VectorXd& start,
                const TaskConfig& c, const MotionChecks* checks) {
  const auto t0 = Clock::now();
  const auto& k = ik.kinematics();
  std::optional<ArmChecker> empty_hand, to_pre_grasp;
  if (checks) {
    empty_hand.emplace(checks->checker.holding(std::nullopt));
    to_pre_grasp.emplace(checks->target ? empty_hand->with_object(*checks->target, checks->target_margin)
                                        : *empty_hand);
  }
  const auto seeds = ik_seeds(ik, start, checks);
  const IkSolver arm = arm_alone(ik);
  SeedFailures failures;
  std::optional<Plan> out_of_reach;  // the first turn's, when the start's own solve fails
  std::size_t tried = 0;
  for (const double turn : approach_turns(c)) {
    const auto targets = turned_grasp(jar_centre, c, turn);
    const auto lifted = [&](double lift) {
      Eigen::Isometry3d t = targets.grasp;
      t.translation().z() += lift;
      return t;
    };
    // Each seed lifts with the arm alone, then (if that fails or touches
    // something) with the whole chain. The lift is a line of IK solutions,
    // as the approach is: one joint-space move of the arm alone swings the
    // jar along an arc that dragged it on the worktop.
    for (std::size_t a = 0; a < 2 * seeds.size(); ++a) {
      const std::size_t i = a / 2;
      if (a % 2 == 0) ++tried;
      const IkSolver& lifter = a % 2 == 0 ? arm : ik;
      Plan p;
      bool jumped = false;
      Eigen::VectorXd pre, at;
      std::vector<Eigen::VectorXd> line, rise;  // pre-grasp to grasp, grasp to lifted, straight
      if (!solve(ik, targets.pre_grasp, seeds[i], IkGoal::kPose, "the pre-grasp pose", pre, p) ||
          !solve_line(ik, targets.pre_grasp, targets.grasp, c.line_spacing, c.line_tolerance, pre, "the grasp pose",
                      line, p, jumped) ||
          !solve_line(lifter, targets.grasp, lifted(c.lift), c.line_spacing, c.line_tolerance, line.back(), "the lift",
                      rise, p, jumped)) {
        if (jumped) {
          if (a % 2 == 1) failures.add(p.message);
        } else if (a == 1) {  // out of reach from the start: not a matter of collisions
          if (!out_of_reach) out_of_reach = p;
          break;
        }
        continue;
      }
      Eigen::VectorXd from = start;
      if (checks) {  // the fingers open before the arm moves and stay so round the jar
        from = with_fingers(k, from, c.open_position);
        pre = with_fingers(k, pre, c.open_position);
        for (auto& q : line) q = with_fingers(k, q, c.open_position);
        for (auto& q : rise) q = with_fingers(k, q, c.open_position);
      }
      at = line.back();
      if (checks) {
        const double step = checks->planner.max_step;
        const auto lift_collision = [&](const std::vector<Eigen::VectorXd>& up) {
          auto why = pose_collision(*empty_hand, {{"the lift", &up.back()}});
          for (std::size_t j = 0; j < up.size() && !why; ++j)
            why = straight_collision(*empty_hand, "the lift", j == 0 ? at : up[j - 1], up[j], step);
          return why;
        };
        auto why = pose_collision(*to_pre_grasp, {{"the pre-grasp pose", &pre}});
        if (!why) why = pose_collision(*empty_hand, {{"the grasp pose", &at}});
        for (std::size_t j = 0; j < line.size() && !why; ++j)
          why = straight_collision(*empty_hand, "the approach onto the jar", j == 0 ? pre : line[j - 1], line[j], step);
        if (!why) why = lift_collision(rise);
        bool back_up_touches = false;
        if (!why) back_up_touches = (why = back_up_collision(*checks, c, rise.back())).has_value();
        // A back-up that would touch something (another jar the arm reached
        // past) with the jar lifted higher, as far as the arm lifts it
        // touching nothing.
        for (double lift = c.lift + c.lift_step; back_up_touches && lift <= c.lift_max + 1e-9; lift += c.lift_step) {
          std::vector<Eigen::VectorXd> higher;
          Plan unused;
          bool unused_jump = false;
          if (!solve_line(lifter, targets.grasp, lifted(lift), c.line_spacing, c.line_tolerance, at, "the lift", higher,
                          unused, unused_jump))
            break;
          for (auto& q : higher) q = with_fingers(k, q, c.open_position);
          if (lift_collision(higher)) break;
          if (back_up_collision(*checks, c, higher.back())) continue;
          rise = std::move(higher);
          why.reset();
          back_up_touches = false;
        }
        if (why) {
          if (a % 2 == 1) failures.add(*why);
          continue;
        }
      }
      const Eigen::VectorXd up = rise.back();
      p.steps = {gripper("open", c.open_position, 0.5)};
      if (!add_move(p, k, "pre-grasp", from, pre, c.speed_scale, checks, to_pre_grasp ? &*to_pre_grasp : nullptr)) {
        if (a % 2 == 1) failures.add(p.message);
        continue;
      }
      // Stopped on the way in or closing (cancelled, or the fingers found
      // nothing), the arm backs out the way it came, fingers open.
      for (const auto& q : line) p.steps.push_back(leaving(slow("approach", q, c), Step::Leave::kBack));
      p.steps.push_back(leaving(gripper("close", 0.0, c.close_time), Step::Leave::kBack));
      p.steps.push_back(leaving(check(Step::Kind::kCheckGrasp, "check the grasp"), Step::Leave::kBack));
      for (const auto& q : rise) p.steps.push_back(slow("lift", q, c));
      p.steps.push_back(check(Step::Kind::kCheckHeld, "check the jar is held"));
      p.cost += travel(k, pre, at) + travel(k, at, up);
      p.planning_seconds = since(t0);
      return p;
    }
  }
  auto p = out_of_reach && failures.empty() ? *out_of_reach : failures.plan(tried);
  p.planning_seconds = since(t0);
  return p;
}

Plan plan_place(const IkSolver& ik, const Eigen::Vector3d& surface_point, double held_jar_centre_height,
                const Eigen::VectorXd& start, const TaskConfig& c, const MotionChecks* checks) {
  const auto t0 = Clock::now();
  const auto& k = ik.kinematics();
  const Eigen::Vector3d held_centre = surface_point + Eigen::Vector3d(0, 0, held_jar_centre_height + c.place_above);
  std::optional<ArmChecker> let_go;
  if (checks) let_go.emplace(checks->checker.holding(std::nullopt));
  const auto seeds = ik_seeds(ik, start, checks);
  const IkSolver arm = arm_alone(ik);
  SeedFailures failures;
  std::optional<Plan> out_of_reach;  // the first turn's, when the start's own solve fails
  std::size_t tried = 0;
  for (const double turn : approach_turns(c)) {
    const auto targets = turned_grasp(held_centre, c, turn);
    Eigen::Isometry3d above = targets.grasp;
    above.translation().z() += c.lift;
    for (std::size_t a = 0; a < 2 * seeds.size(); ++a) {  // the arm alone lowers first, as plan_grasp lifts
      const std::size_t i = a / 2;
      if (a % 2 == 0) ++tried;
      const IkSolver& lowerer = a % 2 == 0 ? arm : ik;
      Plan p;
      bool jumped = false;
      Eigen::VectorXd over, down, back;
      std::vector<Eigen::VectorXd> fall, away;  // above to the place, the place back to the pre-grasp distance
      // The place is solved first and the line up from it after, so that the
      // arm alone lowers onto it from where it reaches: a place 1 m out that
      // the whole chain reaches with the torso down is out of the arm's reach
      // from the torso's height above it. The retreat keeps the open fingers
      // on the line they came in on, as the approach onto a jar does: one
      // joint-space move bowed sideways and the fingers met the jar let go
      // (3 of 20 level-1 runs).
      if (!solve(ik, targets.grasp, seeds[i], IkGoal::kPose, "the place", down, p) ||
          !solve_line(lowerer, targets.grasp, above, c.line_spacing, c.line_tolerance, down, "above the place", fall,
                      p, jumped) ||
          !solve_line(ik, targets.grasp, targets.pre_grasp, c.line_spacing, c.line_tolerance, down, "the retreat",
                      away, p, jumped)) {
        if (jumped) {
          if (a % 2 == 1) failures.add(p.message);
        } else if (a == 1) {
          if (!out_of_reach) out_of_reach = p;
          break;
        }
        continue;
      }
      over = fall.back();  // the line up from the place, turned round to go down it
      std::reverse(fall.begin(), fall.end());
      fall.erase(fall.begin());
      fall.push_back(down);
      for (auto& q : away) q = with_fingers(k, q, c.open_position);
      back = away.back();
      if (checks) {
        const double step = checks->planner.max_step;
        const Eigen::VectorXd open_down = with_fingers(k, down, c.open_position);
        auto why = pose_collision(checks->checker, {{"above the place", &over}, {"the place", &down}});
        if (!why) why = pose_collision(*let_go, {{"the retreat", &back}});
        for (std::size_t j = 0; j < fall.size() && !why; ++j)
          why = straight_collision(checks->checker, "lowering onto the place", j == 0 ? over : fall[j - 1], fall[j],
                                   step);
        for (std::size_t j = 0; j < away.size() && !why; ++j)
          why = straight_collision(*let_go, "the retreat", j == 0 ? open_down : away[j - 1], away[j], step);
        if (why) {
          if (a % 2 == 1) failures.add(*why);
          continue;
        }
      }
      if (!add_move(p, k, "above the place", start, over, c.speed_scale, checks, checks ? &checks->checker : nullptr)) {
        if (a % 2 == 1) failures.add(p.message);
        continue;
      }
      // Stopped on the way down, the arm goes back up with the jar; once it
      // lets go, on along the retreat.
      for (const auto& q : fall) p.steps.push_back(leaving(slow("lower", q, c), Step::Leave::kBack));
      p.steps.push_back(leaving(gripper("open", c.open_position, 0.5), Step::Leave::kOn));
      for (const auto& q : away) p.steps.push_back(leaving(slow("retreat", q, c), Step::Leave::kOn));
      p.cost += travel(k, over, down) + travel(k, down, back);
      p.planning_seconds = since(t0);
      return p;
    }
  }
  auto p = out_of_reach && failures.empty() ? *out_of_reach : failures.plan(tried);
  p.planning_seconds = since(t0);
  return p;
}

Plan plan_release(const TaskConfig& c) {
  Plan p;
  p.steps = {gripper("open", c.open_position, 0.5)};
  return p;
}

Plan plan_grasp_from(const IkSolver& ik, const ArmModel& model, const ArmScene& scene, const BasePose& base,
                     const Eigen::Vector3d& jar_centre, const HeldObject& jar, const Eigen::VectorXd& start,
                     const TaskConfig& c, const JointPlannerConfig& planner) {
  const ArmChecker checker(model, scene, base);
  MotionChecks checks{checker, planner};
  checks.target = SceneObject{"the jar to grasp", jar_centre.head<2>(), jar.radius, jar_centre.z() + jar.height / 2};
  checks.grasped = HeldObject{jar.radius, jar.height, c.grasp_pitch};
  const auto world_to_base = ik.kinematics().base_link_in_world(base.x, base.y, base.yaw).inverse();
  return plan_grasp(ik, world_to_base * jar_centre, start, c, &checks);
}

Plan plan_place_from(const IkSolver& ik, const ArmModel& model, const ArmScene& scene, const BasePose& base,
                     const Eigen::Vector3d& surface_point, const HeldObject& held, const Eigen::VectorXd& start,
                     const TaskConfig& c, const JointPlannerConfig& planner) {
  const ArmChecker checker(model, scene, base, held);
  const MotionChecks checks{checker, planner};
  const auto world_to_base = ik.kinematics().base_link_in_world(base.x, base.y, base.yaw).inverse();
  return plan_place(ik, world_to_base * surface_point, held.height / 2, start, c, &checks);
}

}  // namespace tiago::manipulation
