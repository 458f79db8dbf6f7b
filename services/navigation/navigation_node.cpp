#include "services/navigation/navigation_node.hpp"

#include "common/config.hpp"
#include "common/dds/conversions.hpp"
#include "common/dds/sim_clock.hpp"
#include "common/logging.hpp"
#include "common/robot/kinematics.hpp"
#include "common/robot/robot_description.hpp"
#include "services/mapping/scan_msg.hpp"

#include <cmath>

namespace tiago::navigation {

namespace Code = tiago_msgs::msg::ErrorCode_Constants;
namespace Mode = tiago_msgs::msg::NavigateGoal_Constants;

template <class V> void NavigationConfig::visit(V& v) {
  v("p1", p1, config::AtLeast{0});
  v("p2", p2, config::GreaterThan{0});
  v("max_wheel_speed", max_wheel_speed, config::GreaterThan{0});
  v("max_wheel_acceleration", max_wheel_acceleration, config::GreaterThan{0});
  v("lookahead", lookahead, config::Range{0.05, 2});
  v("position_tolerance", position_tolerance, config::Range{0.005, 1});
  v("heading_tolerance", heading_tolerance, config::Range{0.001, 1});
  v("stop_margin", stop_margin, config::Range{0, 0.5});
  v("obstacle_horizon", obstacle_horizon, config::Range{0, 5});
  v("path_margin", path_margin, config::Range{0, 0.5});
  v("replan_after", replan_after, config::AtLeast{0});
  v("blocked_timeout", blocked_timeout, config::GreaterThan{0});
  v("plan_timeout", plan_timeout, config::GreaterThan{0});
  v("speed_for_timeout", speed_for_timeout, config::GreaterThan{0});
  v("feedback_period", feedback_period, config::GreaterThan{0});
  v("robot", robot);
  v("lockstep", lockstep);
}

NavigationConfig load_navigation_config(const std::string& path) { return config::load<NavigationConfig>(path); }

namespace {

double seconds(Nanos t) { return std::chrono::duration<double>(t).count(); }

/// m: a straight drive ends once its roll-out lands this close short of the distance.
constexpr double kStraightLanding = 0.003;
Nanos nanos(double s) { return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s)); }

}  // namespace

/// The goal being served.
struct NavigationNode::Active {
  enum class Phase { kPlanning, kFollowing, kStraight, kTurning };
  tiago_msgs::msg::NavigateGoal goal;
  std::string id;
  Phase phase{Phase::kFollowing};
  std::optional<PathFollower> follower;
  Eigen::Vector2d target{0, 0};  ///< where the goal ends (for new paths)
  std::uint64_t plan_seq{0};
  Nanos deadline{0}, started{0}, last_tick{-1}, last_feedback{-1'000'000'000'000}, blocked_since{-1},
      last_plan{-1'000'000'000'000};
  Pose2 start, last_pose;
  double driven{0};
  double error_sum{0}, error_max{0};  ///< cross-track error while following, m
  std::size_t error_samples{0};
  double tolerance{0.02}, heading_tolerance{0.035};
  WheelRamp ramp{5.0, 10.15};  ///< turning and driving straight
};

NavigationNode::NavigationNode(dds::Node& node, const NavigationConfig& config) : config_(config) {
  const auto robot = robot::load_robot(config.robot.empty() ? robot::default_robot_file()
                                                            : std::filesystem::path(config.robot));
  wheel_radius_ = robot.base.wheel_radius;
  wheel_separation_ = robot.base.wheel_separation;
  footprint_radius_ = robot.base.footprint_radius;
  wheel_brake_ = robot.base.max_wheel_acceleration;
  const robot::Kinematics k(robot);
  lidar_in_base_ = k.pose(robot.lidar.frame, k.neutral()).translation().head<2>();

  lockstep_ = std::make_unique<dds::LockstepParticipant>(
      node, node.name(), [this](Nanos t) { on_tick(t); }, config.lockstep, [this] {
        return ready_ && wheels_pub_->matched() > 0 && pose_source_->matched() &&
               scan_sub_->matched() > 0 && planner_->servers() > 0;
      });
  wheels_pub_ = node.publisher<tiago_msgs::msg::WheelSpeeds>("cmd/wheels", dds::Qos::reliable());
  pose_source_ = std::make_unique<dds::PoseSource>(node, robot);
  scan_sub_ = node.subscribe<sensor_msgs::msg::LaserScan>("scan", dds::Qos::sensor(), [this](const auto& m) {
    std::lock_guard lock(mutex_);
    scan_ = m;
  });
  planner_ = std::make_unique<dds::PlanClient>(node, "plan", *lockstep_);
  server_ = std::make_unique<dds::NavigateServer>(
      node, "navigate", [this](dds::NavigateServer&, const auto& g) { on_goal(g); },
      [this](dds::NavigateServer&, const auto& id) { on_cancel(id); });
  server_->hold_results_in(lockstep_.get());
  ready_ = true;
}

NavigationNode::~NavigationNode() {
  ready_ = false;
  lockstep_->stop();  // no more ticks
  {
    std::lock_guard lock(mutex_);
    if (active_) finish_locked(Code::CANCELLED, "navigation is stopping");
  }
  // The server and the client hold pointers to the participant: they go first.
  server_.reset();
  planner_.reset();
  lockstep_.reset();
}

std::uint64_t NavigationNode::goals_served() const {
  std::lock_guard lock(mutex_);
  return served_;
}

FollowerConfig NavigationNode::follower() const {
  FollowerConfig f;
  f.controller = {config_.p1, config_.p2, config_.max_wheel_speed, 0.03};
  f.lookahead = config_.lookahead;
  f.max_wheel_acceleration = config_.max_wheel_acceleration;
  f.wheel_radius = wheel_radius_;
  f.wheel_separation = wheel_separation_;
  return f;
}

void NavigationNode::send_wheels(const WheelSpeeds& w) {
  tiago_msgs::msg::WheelSpeeds m;
  m.header(dds::header(lockstep_->now(), "base_link"));
  m.left(w.left);
  m.right(w.right);
  last_sent_ = w;
  wheels_pub_->publish(m);
}

WheelSpeeds NavigationNode::wheels_now_locked() const {
  // Ramps start from what the odometry measures, not from what was sent last.
  if (!wheels_now_) return last_sent_;
  return {(wheels_now_->first - wheels_now_->second * wheel_separation_ / 2) / wheel_radius_,
          (wheels_now_->first + wheels_now_->second * wheel_separation_ / 2) / wheel_radius_};
}

void NavigationNode::finish_locked(std::uint16_t code, const std::string& message) {
  send_wheels({0, 0});
  tiago_msgs::msg::NavigateResult r;
  r.goal_id(active_->goal.goal_id());
  r.error_code(code);
  r.message(message);
  const Pose2 p = pose_.value_or(Pose2{});
  r.final_pose().x(p.x);
  r.final_pose().y(p.y);
  r.final_pose().theta(p.yaw);
  r.distance_driven(active_->driven);
  auto line = fmt::format("navigation: {} ends: {} at ({:.3f}, {:.3f}, {:.3f}), {:.2f} m driven in {:.2f} s",
                          active_->id, message, p.x, p.y, p.yaw, active_->driven,
                          seconds(lockstep_->now() - active_->started));
  if (active_->error_samples > 0)
    line += fmt::format(", path error mean {:.3f} m, max {:.3f} m", active_->error_sum / active_->error_samples,
                        active_->error_max);
  if (code == Code::OK)
    log::info("{}", line);
  else
    log::warn("{}", line);
  server_->send_result(r);
  active_.reset();
  ++served_;
}

void NavigationNode::request_plan_locked(const Pose2& from, const std::string& why) {
  auto& a = *active_;
  tiago_msgs::msg::PlanGoal pg;
  pg.start().x(from.x);
  pg.start().y(from.y);
  pg.goal().x(a.target.x());
  pg.goal().y(a.target.y());
  pg.through_unknown(a.goal.through_unknown());
  a.plan_seq = planner_->send(pg, nanos(config_.plan_timeout), lockstep_.get(), dds::Hold::kUntilResult);
  a.phase = Active::Phase::kPlanning;
  a.last_plan = lockstep_->now();
  if (!why.empty()) log::info("navigation: {} asks for a new path: {}", a.id, why);
}

void NavigationNode::on_cancel(const tiago_msgs::msg::GoalId& id) {
  std::lock_guard lock(mutex_);
  cancels_.push_back(id);
}

void NavigationNode::on_goal(const tiago_msgs::msg::NavigateGoal& g) {
  std::lock_guard lock(mutex_);
  goals_.push_back(g);
}

void NavigationNode::start_locked(const tiago_msgs::msg::NavigateGoal& g) {
  if (active_) finish_locked(Code::CANCELLED, "preempted by " + dds::to_string(g.goal_id()));
  active_ = std::make_unique<Active>();
  auto& a = *active_;
  a.goal = g;
  a.id = dds::to_string(g.goal_id());
  a.tolerance = g.position_tolerance() > 0 ? g.position_tolerance() : config_.position_tolerance;
  a.heading_tolerance = g.heading_tolerance() > 0 ? g.heading_tolerance() : config_.heading_tolerance;
  const Nanos now = lockstep_->now();
  a.started = now;
  if (!pose_) return finish_locked(Code::NAV_NO_POSE, "no pose yet on odom, gps and compass");
  a.start = a.last_pose = *pose_;
  a.ramp = WheelRamp(config_.max_wheel_acceleration, config_.max_wheel_speed, wheels_now_locked());
  const auto path = dds::from_path(g.path());
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  bool finite = std::isfinite(g.goal().x()) && std::isfinite(g.goal().y()) && std::isfinite(g.goal().theta()) &&
                std::isfinite(g.distance());
  for (const auto& p : path) finite = finite && p.allFinite();
  if (!finite) return finish_locked(Code::INVALID_GOAL, "a goal value is not finite");
  switch (g.mode()) {
    case Mode::STOP:
      return finish_locked(Code::OK, "stopped");
    case Mode::TURN_TO:
      a.phase = Active::Phase::kTurning;
      break;
    case Mode::DRIVE_STRAIGHT:
      if (std::abs(g.distance()) > 2.0) return finish_locked(Code::INVALID_GOAL, "drive straight: at most 2 m");
      a.phase = Active::Phase::kStraight;
      length = std::abs(g.distance());
      break;
    case Mode::FOLLOW_PATH:
      if (path.empty()) {
        a.target = {g.goal().x(), g.goal().y()};
        request_plan_locked(*pose_, "");
        length = std::hypot(g.goal().x() - pose_->x, g.goal().y() - pose_->y) * 1.5;
      } else {
        a.target = path.back();
        a.follower.emplace(follower(), path,
                           g.use_final_heading() ? std::optional<double>(g.goal().theta()) : std::nullopt,
                           a.tolerance, wheels_now_locked());
      }
      break;
    default:
      return finish_locked(Code::INVALID_GOAL, fmt::format("unknown mode {}", g.mode()));
  }
  a.deadline = now + nanos(length / config_.speed_for_timeout + 20.0 + (a.plan_seq ? config_.plan_timeout : 0.0));
  log::info("navigation: {} accepted (mode {}, {} waypoints)", a.id, g.mode(), path.size());
}

void NavigationNode::on_tick(Nanos t) {
  if (!ready_) return;
  std::lock_guard lock(mutex_);
  // Requests take effect on the tick after they arrive, whatever the
  // machine's speed: what the robot does repeats run after run.
  std::erase_if(cancels_, [&](const tiago_msgs::msg::GoalId& id) {
    if (!dds::sent_before(id, t)) return false;
    if (active_ && active_->id == dds::to_string(id)) finish_locked(Code::CANCELLED, "cancelled");
    return true;
  });
  if (const auto e = pose_source_->latest()) {
    pose_ = Pose2{e->pose.x, e->pose.y, e->pose.yaw};
    pose_stamp_ = e->stamp;
    wheels_now_ = {e->linear, e->angular};
  }
  // A goal starts from rest. After a goal is cancelled or preempted the
  // wheels still turn, and the robot brakes at their acceleration limit
  // along the way it was going (up to a metre from full speed); a path
  // planned or a ramp started before it stops starts somewhere else.
  const bool rolling = wheels_now_ && (std::abs(wheels_now_->first) > 1e-3 || std::abs(wheels_now_->second) > 1e-3);
  std::erase_if(goals_, [&](const tiago_msgs::msg::NavigateGoal& g) {
    if (!dds::sent_before(g.goal_id(), t)) return false;
    if (rolling) {
      if (active_) finish_locked(Code::CANCELLED, "preempted by " + dds::to_string(g.goal_id()));
      return false;
    }
    start_locked(g);
    return true;
  });
  // The sweep of this tick with the pose of this tick: the simulator sends
  // the scan before the pose, and both before the clock.
  if (scan_ && pose_) {
    const Nanos ts = dds::from_msg(scan_->header().stamp());
    if (ts == pose_stamp_) obstacles_ = scan_points(mapping::to_scan(*scan_), *pose_, lidar_in_base_);
    if (ts <= pose_stamp_) scan_.reset();
  }
  if (!active_ || !pose_) return;
  auto& a = *active_;
  const double dt = a.last_tick < Nanos{0} ? 0.01 : std::max(1e-3, seconds(t - a.last_tick));
  a.last_tick = t;
  const Pose2 p = *pose_;
  a.driven += std::hypot(p.x - a.last_pose.x, p.y - a.last_pose.y);
  a.last_pose = p;
  if (t > a.deadline) return finish_locked(Code::TIMEOUT, "did not arrive in time");

  WheelSpeeds w{0, 0};
  double remaining = 0;
  switch (a.phase) {
    case Active::Phase::kPlanning: {
      const auto r = planner_->result(a.plan_seq);
      if (r && dds::sent_before(r->goal_id(), t)) {
        planner_->forget(a.plan_seq);
        a.phase = Active::Phase::kFollowing;
        if (r->error_code() == Code::OK) {
          a.follower.emplace(follower(), dds::from_path(r->path()),
                             a.goal.use_final_heading() ? std::optional<double>(a.goal.goal().theta()) : std::nullopt,
                             a.tolerance, last_sent_);
        } else if (!a.follower) {
          return finish_locked(r->error_code(), "planning failed: " + r->message());
        } else {
          // The guard keeps the robot safe on the old path meanwhile.
          log::warn("navigation: {} keeps its path, no new one: {}", a.id, r->message());
        }
      } else if (!a.follower) {
        break;  // the first path is not here yet
      }
      [[fallthrough]];
    }
    case Active::Phase::kFollowing: {
      w = a.follower->update(p, dt);
      if (a.follower->state() == FollowState::kDone) return finish_locked(Code::OK, "reached");
      remaining = a.follower->remaining();
      a.error_sum += a.follower->cross_track();
      a.error_max = std::max(a.error_max, a.follower->cross_track());
      ++a.error_samples;
      // Something on the path that the path did not allow for (a chair
      // moved since the map was made, or a wrong path): a new one round it,
      // while there is still room to steer.
      if (obstacles_ && a.phase == Active::Phase::kFollowing && t - a.last_plan >= nanos(config_.replan_after)) {
        const double horizon = std::min(config_.obstacle_horizon, remaining - a.tolerance);
        if (const auto block = path_blocked_at(a.follower->path(), a.follower->progress(), horizon, *obstacles_,
                                               footprint_radius_ + config_.path_margin))
          request_plan_locked(p, fmt::format("something at ({:.2f}, {:.2f}) is on the path {:.2f} m ahead",
                                             block->point.x(), block->point.y(), block->along));
      }
      break;
    }
    case Active::Phase::kTurning: {
      const double e = wrap_angle(a.goal.goal().theta() - p.yaw);
      if (std::abs(e) <= a.heading_tolerance) return finish_locked(Code::OK, "turned");
      w = turn_on_the_spot(a.ramp, p, a.goal.goal().theta(), follower(), dt);
      break;
    }
    case Active::Phase::kStraight: {
      const double d = a.goal.distance();
      const double along = (p.x - a.start.x) * std::cos(a.start.yaw) + (p.y - a.start.y) * std::sin(a.start.yaw);
      remaining = std::abs(d) - std::copysign(1.0, d) * along;
      // The wheels stop within their acceleration limit once told to: the
      // command ends where the roll-out lands on the distance, not short of
      // it by the tolerance (2 cm short, a stand-point in the margin leaves
      // the arm reaching 2 cm further than its IK was chosen for).
      const double speed = wheels_now_ ? std::abs(wheels_now_->first) : 0.0;
      const double roll_out = speed * speed / (2 * wheel_brake_ * wheel_radius_);
      if (remaining - roll_out <= std::min(a.tolerance, kStraightLanding))
        return finish_locked(Code::OK, "drove straight");
      // The seed's distance law, and its heading law holding the start's heading.
      const double v = std::clamp(config_.p2 * remaining, 1.0, config_.max_wheel_speed / 2);
      const double turn = config_.p1 * wrap_angle(a.start.yaw - p.yaw);
      w = a.ramp.apply(d > 0 ? WheelSpeeds{v - turn, v + turn} : WheelSpeeds{-v - turn, -v + turn}, dt);
      if (d < 0) remaining = 0;  // the lidar cannot see behind: no guard
      break;
    }
  }
  // The guard: forward motion no faster than the robot can brake from
  // before anything the lidar sees in its way.
  if (obstacles_ && w.left + w.right > 0) {
    GuardConfig g;
    g.footprint_radius = footprint_radius_;
    g.stop_margin = config_.stop_margin;
    g.deceleration = 0.8 * config_.max_wheel_acceleration * wheel_radius_;
    const auto ahead = in_base_frame(*obstacles_, p);
    // The arc the command drives: curvature = turn rate / speed.
    const double curvature = 2 * (w.right - w.left) / (wheel_separation_ * (w.right + w.left));
    const double safe = safe_speed(ahead, remaining, g, curvature);
    const double speed = wheel_radius_ * (w.left + w.right) / 2;
    if (speed > safe) {
      const double k = safe / speed;
      w = {w.left * k, w.right * k};
    }
    if (safe < 0.02) {
      if (a.blocked_since < Nanos{0}) {
        a.blocked_since = t;
        log::warn("navigation: {} stops: something {:.2f} m ahead", a.id, clearance_ahead(ahead, g, curvature));
      }
      const double blocked = seconds(t - a.blocked_since);
      if (blocked > config_.blocked_timeout) return finish_locked(Code::NAV_BLOCKED, "the way stayed blocked");
      // The map has the obstacle by now: ask again for a way round it.
      if (a.goal.mode() == Mode::FOLLOW_PATH && a.phase == Active::Phase::kFollowing &&
          t - a.last_plan >= nanos(config_.replan_after))
        request_plan_locked(p, fmt::format("blocked for {:.1f} s", blocked));
    } else if (a.blocked_since >= Nanos{0}) {
      a.blocked_since = Nanos{-1};
      log::info("navigation: {} moves on", a.id);
    }
  }
  log::trace("navigation: t {} pose {:.6f} {:.6f} {:.6f} wheels {:.6f} {:.6f}", t.count(), p.x, p.y, p.yaw, w.left, w.right);
  send_wheels(w);
  if (t - a.last_feedback >= nanos(config_.feedback_period)) {
    a.last_feedback = t;
    tiago_msgs::msg::NavigateFeedback f;
    f.goal_id(a.goal.goal_id());
    f.distance_remaining(remaining);
    f.pose().x(p.x);
    f.pose().y(p.y);
    f.pose().theta(p.yaw);
    server_->publish_feedback(f);
  }
}

}  // namespace tiago::navigation
