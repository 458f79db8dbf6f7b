#pragma once
/// @file
/// What tiago_navigation decides, tick by tick, without DDS: a navigate
/// request's life (start, plan, follow, drive straight, turn, stop,
/// cancel, preemption, timeout), the guard's speed cap from the latest
/// lidar sweep, the replanning policy when something lies on the path, and
/// the blocked timeout. The adapter (navigation_node.hpp) turns topics into
/// calls of a Navigator and its Port back into topics.

#include "common/clock.hpp"
#include "services/mapping/cspace.hpp"
#include "services/navigation/controller.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace tiago::navigation {

/// Tuning (deploy/config/navigation.yaml). The robot's own limits come
/// from its description (RobotLimits).
struct NavigationConfig {
  double p1{4.0};                   ///< the seed's heading gain
  double p2{10.0};                  ///< the seed's distance gain (the seed used 2; see controller.hpp)
  double max_wheel_speed{10.15};    ///< rad/s
  double max_wheel_acceleration{5.0};  ///< rad/s^2
  double lookahead{0.35};           ///< m
  double position_tolerance{0.02};  ///< m, when a request gives none
  double heading_tolerance{0.035};  ///< rad, when a request gives none
  double stop_margin{0.02};         ///< m kept between the footprint and what the lidar sees ahead
                                    ///< (under the cspace's margin, or planned paths would block)
  double obstacle_horizon{1.5};     ///< m ahead along the path to look for what the lidar sees on it
  double path_margin{0.01};         ///< m a path must keep between the footprint and what the lidar sees
  double goal_margin{0.05};         ///< m the end of a path must keep so (else a new path, whose end
                                    ///< the planner moves; under the cspace's margin, or ends would move for ever)
  double replan_after{0.5};         ///< s between requests for a new path while the way is blocked
  double blocked_timeout{10.0};     ///< s blocked before giving up with NAV_BLOCKED
  double plan_timeout{10.0};        ///< s of simulation time for a plan request
  double speed_for_timeout{0.1};    ///< m/s: a goal times out after length / this + 20 s
  double feedback_period{0.2};      ///< s between feedback messages
  std::string robot;                ///< robot description; empty: deploy/robots/tiago.yaml
  /// The room's surfaces (the places file; empty: deploy/places/kitchen.yaml):
  /// what the camera sees near one is that surface, not in the way.
  std::string places;
  /// What the head camera saw standing on the floor (perception's
  /// height_map, as it was kSettled before the tick) is in the way too, as
  /// the lidar's returns are: a chair's seat, a box under the lidar's plane.
  mapping::SeenLayerConfig seen_layer;
  double seen_range{2.5};           ///< m from the robot within which seen cells count
  bool lockstep{true};

  template <class V> void visit(V& v);
};

NavigationConfig load_navigation_config(const std::string& path);

/// The base's geometry and limits, from the robot description.
struct RobotLimits {
  double wheel_radius{0};       ///< m
  double wheel_separation{0};   ///< m
  double footprint_radius{0};   ///< m
  double wheel_brake{0};        ///< rad/s^2: the wheels stop at this acceleration
};

/// A navigate request.
struct Request {
  enum class Mode { kFollowPath, kDriveStraight, kTurnTo, kStop, kUnknown };
  std::string id;                    ///< for the log and for cancels
  Mode mode{Mode::kFollowPath};
  int raw_mode{0};                   ///< the mode as sent, for the log and for an unknown one
  std::vector<Eigen::Vector2d> path; ///< kFollowPath: empty means plan to `goal`
  Pose2 goal;                        ///< where to end (yaw: final heading, or kTurnTo's heading)
  bool use_final_heading{false};
  bool through_unknown{false};       ///< plan through unseen floor (exploration only)
  double position_tolerance{0};      ///< m, 0: the configured one
  double heading_tolerance{0};       ///< rad, 0: the configured one
  double distance{0};                ///< m, kDriveStraight (negative: backward)
  double max_speed{0};               ///< m/s of each wheel's rim (so of the base too), 0: the configured limit
};

/// How a request ended.
struct Result {
  enum class Status { kOk, kTimeout, kCancelled, kInvalidGoal, kBlocked, kNoPose, kPlanFailed };
  std::string id;         ///< the request's
  Status status{Status::kOk};
  int plan_code{0};       ///< kPlanFailed: the planner's error code
  std::string message;
  Pose2 final_pose;
  double distance_driven{0};  ///< m
};

struct PlanRequest {
  Eigen::Vector2d start{0, 0}, goal{0, 0};
  bool through_unknown{false};
};

struct PlanReply {
  bool ok{false};
  int code{0};                        ///< the planner's error code
  std::string message;
  std::vector<Eigen::Vector2d> path;
};

struct Feedback {
  std::string id;                ///< the request's
  double distance_remaining{0};  ///< m
  Pose2 pose;
};

/// Where the Navigator's decisions go, in the order it makes them.
class Port {
 public:
  virtual ~Port() = default;
  virtual void wheels(const WheelSpeeds& w) = 0;
  virtual void result(const Result& r) = 0;
  virtual void feedback(const Feedback& f) = 0;
  /// Sends a plan request; returns its sequence number (never 0).
  virtual std::uint64_t plan(const PlanRequest& r) = 0;
  /// The reply to plan request `seq`, once it counts at tick `t` (sent
  /// before it); the Port forgets it when it hands it over.
  virtual std::optional<PlanReply> plan_reply(std::uint64_t seq, Nanos t) = 0;
};

/// What the robot measures, as of this tick.
struct Measured {
  std::optional<Pose2> pose;
  /// The odometry's forward (m/s) and turning (rad/s) speed.
  std::optional<std::pair<double, double>> odometry;
};

class Navigator {
 public:
  Navigator(const NavigationConfig& config, const RobotLimits& robot, Port& port);
  ~Navigator();
  Navigator(const Navigator&) = delete;
  Navigator& operator=(const Navigator&) = delete;

  /// A new request at `now`. A robot still rolling ends the active request
  /// ("preempted") and cannot start the new one yet: false, offer it again
  /// on a later tick. Otherwise it starts (ending the active one) and true.
  bool offer(const Request& r, Nanos now, const Measured& m);
  /// Cancels request `id` if it is the active one.
  void cancel(const std::string& id, Nanos now, const Measured& m);
  /// One control tick: sends the wheel command (and maybe a plan request,
  /// feedback or the result). `obstacles`: the latest lidar sweep's returns
  /// in the world frame, if there is one; `unseen`: earlier returns where
  /// the scanner is blind now (SweepMemory), which the guard stops before
  /// without its margin.
  void tick(Nanos t, const Measured& m, const std::vector<Eigen::Vector2d>* obstacles,
            const std::vector<Eigen::Vector2d>* unseen = nullptr);
  /// Ends the active request, if any, with `message` (kCancelled).
  void stop(Nanos now, const Measured& m, const std::string& message);

  bool active() const { return active_ != nullptr; }
  std::uint64_t served() const { return served_; }

 private:
  struct Active;
  FollowerConfig follower() const;
  /// rad/s: the configured limit, or the active request's lower one.
  double wheel_limit() const;
  /// The wheels' speeds now (rad/s), from the odometry's velocity.
  WheelSpeeds wheels_now(const Measured& m) const;
  void start(const Request& r, Nanos now, const Measured& m);
  void finish(Result::Status status, const std::string& message, Nanos now, const Measured& m, int plan_code = 0);
  void request_plan(const Pose2& from, const std::string& why, Nanos now);
  void send_wheels(const WheelSpeeds& w);

  NavigationConfig config_;
  RobotLimits robot_;
  Port& port_;
  std::unique_ptr<Active> active_;
  std::uint64_t served_{0};
  WheelSpeeds last_sent_;
};

}  // namespace tiago::navigation
