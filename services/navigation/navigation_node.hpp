#pragma once
/// @file
/// tiago_navigation's DDS adapter: serves `navigate` (follow a path, or plan
/// one to a goal through `plan`; drive straight; turn in place; stop) by
/// sending cmd/wheels each control tick from the pose (odom, gps and compass),
/// and stops for anything the lidar sees in the way.

#include "common/dds/action.hpp"
#include "common/dds/lockstep.hpp"
#include "common/dds/node.hpp"
#include "common/dds/pose_source.hpp"
#include "services/navigation/controller.hpp"
#include "services/navigation/obstacle_guard.hpp"

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <string>
#include <vector>

namespace tiago::navigation {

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
  double replan_after{0.5};         ///< s between requests for a new path while the way is blocked
  double blocked_timeout{10.0};     ///< s blocked before giving up with NAV_BLOCKED
  double plan_timeout{10.0};        ///< s of simulation time for a plan request
  double speed_for_timeout{0.1};    ///< m/s: a goal times out after length / this + 20 s
  double feedback_period{0.2};      ///< s between feedback messages
  std::string robot;                ///< robot description; empty: deploy/robots/tiago.yaml
  bool lockstep{true};

  template <class V> void visit(V& v);
};

NavigationConfig load_navigation_config(const std::string& path);

class NavigationNode {
 public:
  NavigationNode(dds::Node& node, const NavigationConfig& config);
  ~NavigationNode();

  std::uint64_t goals_served() const;

 private:
  struct Active;
  void on_goal(const tiago_msgs::msg::NavigateGoal& g);
  void on_cancel(const tiago_msgs::msg::GoalId& id);
  void start_locked(const tiago_msgs::msg::NavigateGoal& g);
  void on_tick(Nanos t);
  /// Ends the active goal (caller holds mutex_), and stops the wheels.
  void finish_locked(std::uint16_t code, const std::string& message);
  /// The wheels' speeds now (rad/s), from the odometry's velocity.
  WheelSpeeds wheels_now_locked() const;
  /// Asks the planner for a way from `from` to the goal (caller holds mutex_).
  void request_plan_locked(const Pose2& from, const std::string& why);
  void send_wheels(const WheelSpeeds& w);
  FollowerConfig follower() const;

  NavigationConfig config_;
  double wheel_radius_{0.0985}, wheel_separation_{0.4044}, footprint_radius_{0.265};
  double wheel_brake_{5.08};  ///< rad/s^2: the robot's wheels stop at this (robot file)
  Eigen::Vector2d lidar_in_base_{0.202, 0};
  std::atomic<bool> ready_{false};
  mutable std::mutex mutex_;
  std::optional<Pose2> pose_;
  Nanos pose_stamp_{-1};
  std::optional<std::pair<double, double>> wheels_now_;  ///< m/s, rad/s: the odometry's, this tick
  std::optional<sensor_msgs::msg::LaserScan> scan_;  ///< arrived, not yet placed in the world
  /// The latest sweep's returns in the world frame, placed with the pose
  /// of the sweep's own tick (a sweep comes every 10 ticks; the robot moves on).
  std::optional<std::vector<Eigen::Vector2d>> obstacles_;
  std::unique_ptr<Active> active_;
  std::vector<tiago_msgs::msg::NavigateGoal> goals_;  ///< arrived, to start on the tick after they were sent
  std::vector<tiago_msgs::msg::GoalId> cancels_;     ///< arrived, to apply on the next tick
  std::uint64_t served_{0};
  WheelSpeeds last_sent_;
  std::unique_ptr<dds::LockstepParticipant> lockstep_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::WheelSpeeds>> wheels_pub_;
  std::unique_ptr<dds::PoseSource> pose_source_;
  std::unique_ptr<dds::Subscriber<sensor_msgs::msg::LaserScan>> scan_sub_;
  std::unique_ptr<dds::PlanClient> planner_;
  std::unique_ptr<dds::NavigateServer> server_;
};

}  // namespace tiago::navigation
