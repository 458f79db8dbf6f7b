#include "services/navigation/navigator.hpp"

#include "common/config.hpp"
#include "common/logging.hpp"
#include "services/navigation/obstacle_guard.hpp"

#include <cmath>
#include <tuple>

namespace tiago::navigation {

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
  v("goal_margin", goal_margin, config::Range{0, 0.5});
  v("replan_after", replan_after, config::AtLeast{0});
  v("blocked_timeout", blocked_timeout, config::GreaterThan{0});
  v("plan_timeout", plan_timeout, config::GreaterThan{0});
  v("speed_for_timeout", speed_for_timeout, config::GreaterThan{0});
  v("feedback_period", feedback_period, config::GreaterThan{0});
  v("robot", robot);
  v("places", places);
  v("seen_layer", seen_layer);
  v("seen_range", seen_range, config::AtLeast{0});
  v("lockstep", lockstep);
}

NavigationConfig load_navigation_config(const std::string& path) { return config::load<NavigationConfig>(path); }

namespace {

/// m: a straight drive ends once its roll-out lands this close short of the distance.
constexpr double kStraightLanding = 0.003;

}  // namespace

/// The request being served.
struct Navigator::Active {
  enum class Phase { kPlanning, kFollowing, kStraight, kTurning };
  explicit Active(const NavigationConfig& c) : ramp(c.max_wheel_acceleration, c.max_wheel_speed) {}
  Request request;
  Phase phase{Phase::kFollowing};
  std::optional<PathFollower> follower;
  Eigen::Vector2d target{0, 0};  ///< where the request ends (for new paths)
  std::uint64_t plan_seq{0};
  /// The plan asked for was for an end that something the lidar sees
  /// blocks (there, `end_block`): without a new path the request fails.
  bool end_blocked{false};
  Eigen::Vector2d end_block{0, 0};
  Nanos deadline{0}, started{0}, last_tick{-1}, last_feedback{-1'000'000'000'000}, blocked_since{-1},
      last_plan{-1'000'000'000'000};
  Pose2 start, last_pose;
  double driven{0};
  double error_sum{0}, error_max{0};  ///< cross-track error while following, m
  std::size_t error_samples{0};
  double tolerance{0.02}, heading_tolerance{0.035};
  WheelRamp ramp;  ///< turning and driving straight
};

Navigator::Navigator(const NavigationConfig& config, const RobotLimits& robot, Port& port)
    : config_(config), robot_(robot), port_(port) {}

Navigator::~Navigator() = default;

double Navigator::wheel_limit() const {
  if (!active_ || active_->request.max_speed <= 0) return config_.max_wheel_speed;
  return std::min(config_.max_wheel_speed, active_->request.max_speed / robot_.wheel_radius);
}

FollowerConfig Navigator::follower() const {
  FollowerConfig f;
  f.controller = {config_.p1, config_.p2, wheel_limit(), 0.03};
  f.lookahead = config_.lookahead;
  f.max_wheel_acceleration = config_.max_wheel_acceleration;
  f.wheel_radius = robot_.wheel_radius;
  f.wheel_separation = robot_.wheel_separation;
  return f;
}

void Navigator::send_wheels(const WheelSpeeds& w) {
  last_sent_ = w;
  port_.wheels(w);
}

WheelSpeeds Navigator::wheels_now(const Measured& m) const {
  // Ramps start from what the odometry measures, not from what was sent last.
  if (!m.odometry) return last_sent_;
  const auto [v, omega] = *m.odometry;
  return {(v - omega * robot_.wheel_separation / 2) / robot_.wheel_radius,
          (v + omega * robot_.wheel_separation / 2) / robot_.wheel_radius};
}

void Navigator::finish(Result::Status status, const std::string& message, Nanos now, const Measured& m,
                       int plan_code) {
  send_wheels({0, 0});
  Result r;
  r.id = active_->request.id;
  r.status = status;
  r.plan_code = plan_code;
  r.message = message;
  r.final_pose = m.pose.value_or(Pose2{});
  r.distance_driven = active_->driven;
  const Pose2& p = r.final_pose;
  auto line = fmt::format("navigation: {} ends: {} at ({:.3f}, {:.3f}, {:.3f}), {:.2f} m driven in {:.2f} s",
                          active_->request.id, message, p.x, p.y, p.yaw, active_->driven,
                          to_seconds(now - active_->started));
  if (active_->error_samples > 0)
    line += fmt::format(", path error mean {:.3f} m, max {:.3f} m", active_->error_sum / active_->error_samples,
                        active_->error_max);
  if (status == Result::Status::kOk)
    log::info("{}", line);
  else
    log::warn("{}", line);
  port_.result(r);
  active_.reset();
  ++served_;
}

void Navigator::request_plan(const Pose2& from, const std::string& why, Nanos now) {
  auto& a = *active_;
  a.plan_seq = port_.plan({{from.x, from.y}, a.target, a.request.through_unknown});
  a.end_blocked = false;
  a.phase = Active::Phase::kPlanning;
  a.last_plan = now;
  if (!why.empty()) log::info("navigation: {} asks for a new path: {}", a.request.id, why);
}

void Navigator::cancel(const std::string& id, Nanos now, const Measured& m) {
  if (active_ && active_->request.id == id) finish(Result::Status::kCancelled, "cancelled", now, m);
}

void Navigator::stop(Nanos now, const Measured& m, const std::string& message) {
  if (active_) finish(Result::Status::kCancelled, message, now, m);
}

bool Navigator::offer(const Request& r, Nanos now, const Measured& m) {
  // A request starts from rest. After one is cancelled or preempted the
  // wheels still turn, and the robot brakes at their acceleration limit
  // along the way it was going (up to a metre from full speed); a path
  // planned or a ramp started before it stops starts somewhere else.
  const bool rolling =
      m.odometry && (std::abs(m.odometry->first) > 1e-3 || std::abs(m.odometry->second) > 1e-3);
  if (rolling) {
    if (active_) finish(Result::Status::kCancelled, "preempted by " + r.id, now, m);
    return false;
  }
  start(r, now, m);
  return true;
}

void Navigator::start(const Request& g, Nanos now, const Measured& m) {
  using Status = Result::Status;
  if (active_) finish(Status::kCancelled, "preempted by " + g.id, now, m);
  active_ = std::make_unique<Active>(config_);
  auto& a = *active_;
  a.request = g;
  a.tolerance = g.position_tolerance > 0 ? g.position_tolerance : config_.position_tolerance;
  a.heading_tolerance = g.heading_tolerance > 0 ? g.heading_tolerance : config_.heading_tolerance;
  a.started = now;
  if (!m.pose) return finish(Status::kNoPose, "no pose yet on odom, gps and compass", now, m);
  a.start = a.last_pose = *m.pose;
  const auto& path = g.path;
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  bool finite = std::isfinite(g.goal.x) && std::isfinite(g.goal.y) && std::isfinite(g.goal.yaw) &&
                std::isfinite(g.distance);
  for (const auto& p : path) finite = finite && p.allFinite();
  if (!finite) return finish(Status::kInvalidGoal, "a goal value is not finite", now, m);
  for (const auto& [name, value, unit] : {std::tuple{"position_tolerance", g.position_tolerance, "m"},
                                          std::tuple{"heading_tolerance", g.heading_tolerance, "rad"},
                                          std::tuple{"max_speed", g.max_speed, "m/s"}})
    if (!(std::isfinite(value) && value >= 0))
      return finish(Status::kInvalidGoal,
                    fmt::format("{} {} {}: expected 0 (the configured one) or more", name, value, unit), now, m);
  a.ramp = WheelRamp(config_.max_wheel_acceleration, wheel_limit(), wheels_now(m));
  switch (g.mode) {
    case Request::Mode::kStop:
      return finish(Status::kOk, "stopped", now, m);
    case Request::Mode::kTurnTo:
      a.phase = Active::Phase::kTurning;
      break;
    case Request::Mode::kDriveStraight:
      if (std::abs(g.distance) > 2.0) return finish(Status::kInvalidGoal, "drive straight: at most 2 m", now, m);
      a.phase = Active::Phase::kStraight;
      length = std::abs(g.distance);
      break;
    case Request::Mode::kFollowPath:
      if (path.empty()) {
        a.target = {g.goal.x, g.goal.y};
        request_plan(*m.pose, "", now);
        length = std::hypot(g.goal.x - m.pose->x, g.goal.y - m.pose->y) * 1.5;
      } else {
        a.target = path.back();
        a.follower.emplace(follower(), path, g.use_final_heading ? std::optional<double>(g.goal.yaw) : std::nullopt,
                           a.tolerance, wheels_now(m));
      }
      break;
    case Request::Mode::kUnknown:
      return finish(Status::kInvalidGoal, fmt::format("unknown mode {}", g.raw_mode), now, m);
  }
  a.deadline = now + from_seconds(length / config_.speed_for_timeout + 20.0 + (a.plan_seq ? config_.plan_timeout : 0.0));
  log::info("navigation: {} accepted (mode {}, {} waypoints)", a.request.id, g.raw_mode, path.size());
}

void Navigator::tick(Nanos t, const Measured& m, const std::vector<Eigen::Vector2d>* obstacles,
                     const std::vector<Eigen::Vector2d>* unseen) {
  using Status = Result::Status;
  if (!active_ || !m.pose) return;
  auto& a = *active_;
  const double dt = a.last_tick < Nanos{0} ? 0.01 : std::max(1e-3, to_seconds(t - a.last_tick));
  a.last_tick = t;
  const Pose2 p = *m.pose;
  a.driven += std::hypot(p.x - a.last_pose.x, p.y - a.last_pose.y);
  a.last_pose = p;
  if (t > a.deadline) return finish(Status::kTimeout, "did not arrive in time", t, m);

  WheelSpeeds w{0, 0};
  double remaining = 0;
  switch (a.phase) {
    case Active::Phase::kPlanning: {
      const auto r = port_.plan_reply(a.plan_seq, t);
      if (r) {
        a.phase = Active::Phase::kFollowing;
        if (r->ok) {
          a.follower.emplace(follower(), r->path,
                             a.request.use_final_heading ? std::optional<double>(a.request.goal.yaw) : std::nullopt,
                             a.tolerance, last_sent_);
        } else if (!a.follower) {
          return finish(Status::kPlanFailed, "planning failed: " + r->message, t, m, r->code);
        } else if (a.end_blocked) {
          return finish(Status::kPlanFailed,
                        fmt::format("something at ({:.2f}, {:.2f}) blocks the end of the path, and planning failed: {}",
                                    a.end_block.x(), a.end_block.y(), r->message),
                        t, m, r->code);
        } else {
          // The guard keeps the robot safe on the old path meanwhile.
          log::warn("navigation: {} keeps its path, no new one: {}", a.request.id, r->message);
        }
      } else if (!a.follower) {
        break;  // the first path is not here yet
      }
      [[fallthrough]];
    }
    case Active::Phase::kFollowing: {
      w = a.follower->update(p, dt);
      if (a.follower->state() == FollowState::kDone) return finish(Status::kOk, "reached", t, m);
      remaining = a.follower->remaining();
      a.error_sum += a.follower->cross_track();
      a.error_max = std::max(a.error_max, a.follower->cross_track());
      ++a.error_samples;
      // Something on the path that the path did not allow for (a chair
      // moved since the map was made, or a wrong path): a new one round it,
      // while there is still room to steer.
      if (obstacles && a.phase == Active::Phase::kFollowing && t - a.last_plan >= from_seconds(config_.replan_after)) {
        const double horizon = std::min(config_.obstacle_horizon, remaining - a.tolerance);
        if (const auto block = path_blocked_at(a.follower->path(), a.follower->progress(), horizon, *obstacles,
                                               robot_.footprint_radius + config_.path_margin))
          request_plan(p,
                       fmt::format("something at ({:.2f}, {:.2f}) is on the path {:.2f} m ahead", block->point.x(),
                                   block->point.y(), block->along),
                       t);
      }
      // The end of the path too near something the lidar sees now (a
      // frontier's end planned through unseen floor beside a wall the robot
      // could not see yet): a new path, whose end the planner moves to
      // where the robot fits. Driven to the old end, the tucked arm, which
      // reaches further than the base, met the wall.
      if (obstacles && a.phase == Active::Phase::kFollowing && t - a.last_plan >= from_seconds(config_.replan_after)) {
        const Eigen::Vector2d end = a.follower->path().back();
        const Eigen::Vector2d* nearest = nullptr;
        for (const auto& q : *obstacles)
          if (!nearest || (q - end).squaredNorm() < (*nearest - end).squaredNorm()) nearest = &q;
        if (nearest && (*nearest - end).norm() < robot_.footprint_radius + config_.goal_margin) {
          request_plan(p,
                       fmt::format("something at ({:.2f}, {:.2f}) is {:.2f} m from the end of the path", nearest->x(),
                                   nearest->y(), (*nearest - end).norm()),
                       t);
          a.end_blocked = true;
          a.end_block = *nearest;
        }
      }
      break;
    }
    case Active::Phase::kTurning: {
      const double e = wrap_angle(a.request.goal.yaw - p.yaw);
      if (std::abs(e) <= a.heading_tolerance) return finish(Status::kOk, "turned", t, m);
      w = turn_on_the_spot(a.ramp, p, a.request.goal.yaw, follower(), dt);
      break;
    }
    case Active::Phase::kStraight: {
      const double d = a.request.distance;
      const double along = (p.x - a.start.x) * std::cos(a.start.yaw) + (p.y - a.start.y) * std::sin(a.start.yaw);
      remaining = std::abs(d) - std::copysign(1.0, d) * along;
      // The wheels stop within their acceleration limit once told to: the
      // command ends where the roll-out lands on the distance, not short of
      // it by the tolerance (2 cm short, a stand-point in the margin leaves
      // the arm reaching 2 cm further than its IK was chosen for).
      const double speed = m.odometry ? std::abs(m.odometry->first) : 0.0;
      const double roll_out = speed * speed / (2 * robot_.wheel_brake * robot_.wheel_radius);
      if (remaining - roll_out <= std::min(a.tolerance, kStraightLanding))
        return finish(Status::kOk, "drove straight", t, m);
      // The seed's distance law, and its heading law holding the start's heading.
      const double v = std::min(std::clamp(config_.p2 * remaining, 1.0, config_.max_wheel_speed / 2), wheel_limit());
      const double turn = config_.p1 * wrap_angle(a.start.yaw - p.yaw);
      w = a.ramp.apply(d > 0 ? WheelSpeeds{v - turn, v + turn} : WheelSpeeds{-v - turn, -v + turn}, dt);
      if (d < 0) remaining = 0;  // the lidar cannot see behind: no guard
      break;
    }
  }
  // The guard: forward motion no faster than the robot can brake from
  // before anything the lidar sees in its way, or saw where it is blind now
  // (without the margin).
  if ((obstacles || unseen) && w.left + w.right > 0) {
    GuardConfig g;
    g.footprint_radius = robot_.footprint_radius;
    g.stop_margin = config_.stop_margin;
    g.deceleration = 0.8 * config_.max_wheel_acceleration * robot_.wheel_radius;
    GuardConfig g_unseen = g;
    g_unseen.stop_margin = 0;
    const auto ahead = obstacles ? in_base_frame(*obstacles, p) : std::vector<Eigen::Vector2d>{};
    const auto unseen_ahead = unseen ? in_base_frame(*unseen, p) : std::vector<Eigen::Vector2d>{};
    // The arc the command drives: curvature = turn rate / speed.
    const double curvature = 2 * (w.right - w.left) / (robot_.wheel_separation * (w.right + w.left));
    const double safe =
        std::min(safe_speed(ahead, remaining, g, curvature), safe_speed(unseen_ahead, remaining, g_unseen, curvature));
    // The speed of the footprint's edge, not of its centre: on a tight arc
    // the wheels take longer to stop than the centre's speed tells. In
    // level 3 seed 20 the base pivoted at 0.09 m/s of its centre; after
    // the guard's stop it rolled 3.3 cm on and turned 0.16 rad, into a
    // chair's leg.
    const double turn = robot_.wheel_radius * (w.right - w.left) / robot_.wheel_separation;
    const double speed = robot_.wheel_radius * (w.left + w.right) / 2 + std::abs(turn) * robot_.footprint_radius;
    if (speed > safe) {
      const double k = safe / speed;
      w = {w.left * k, w.right * k};
    }
    if (safe < 0.02) {
      // What stops the robot, in the world frame, for the log and the result.
      auto first = first_in_the_way(ahead, g, curvature);
      if (const auto hidden = first_in_the_way(unseen_ahead, g_unseen, curvature);
          hidden && (!first || hidden->distance < first->distance))
        first = hidden;
      const Eigen::Vector2d local = first ? first->point : Eigen::Vector2d::Zero();
      const Eigen::Vector2d where(p.x + std::cos(p.yaw) * local.x() - std::sin(p.yaw) * local.y(),
                                  p.y + std::sin(p.yaw) * local.x() + std::cos(p.yaw) * local.y());
      if (a.blocked_since < Nanos{0}) {
        a.blocked_since = t;
        log::warn("navigation: {} stops: something at ({:.2f}, {:.2f}), {:.2f} m ahead", a.request.id, where.x(),
                  where.y(), first ? first->distance : INFINITY);
      }
      const double blocked = to_seconds(t - a.blocked_since);
      if (blocked > config_.blocked_timeout)
        return finish(Status::kBlocked,
                      fmt::format("blocked by an obstacle at ({:.2f}, {:.2f}) for {:.1f} s", where.x(), where.y(),
                                  blocked),
                      t, m);
      // The map has the obstacle by now: ask again for a way round it.
      if (a.request.mode == Request::Mode::kFollowPath && a.phase == Active::Phase::kFollowing &&
          t - a.last_plan >= from_seconds(config_.replan_after))
        request_plan(p, fmt::format("blocked for {:.1f} s", blocked), t);
    } else if (a.blocked_since >= Nanos{0}) {
      a.blocked_since = Nanos{-1};
      log::info("navigation: {} moves on", a.request.id);
    }
  }
  log::trace("navigation: t {} pose {:.6f} {:.6f} {:.6f} wheels {:.6f} {:.6f}", t.count(), p.x, p.y, p.yaw, w.left,
             w.right);
  send_wheels(w);
  if (t - a.last_feedback >= from_seconds(config_.feedback_period)) {
    a.last_feedback = t;
    port_.feedback({a.request.id, remaining, p});
  }
}

}  // namespace tiago::navigation
