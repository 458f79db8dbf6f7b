#pragma once
/// @file
/// tiago_navigation's DDS adapter: serves `navigate` (follow a path, or plan
/// one to a goal through `plan`; drive straight; turn in place; stop) by
/// handing requests, cancels, the pose (odom, gps and compass) and each
/// lidar sweep to a Navigator (navigator.hpp) every control tick, and its
/// wheel commands, plan requests, feedback and results back to the topics.

#include "common/dds/stamped_history.hpp"
#include "common/dds/action.hpp"
#include "common/dds/lockstep.hpp"
#include "common/dds/node.hpp"
#include "common/dds/pose_source.hpp"
#include "services/navigation/navigator.hpp"
#include "services/navigation/obstacle_guard.hpp"

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace tiago::navigation {

class NavigationNode : private Port {
 public:
  NavigationNode(dds::Node& node, const NavigationConfig& config);
  ~NavigationNode() override;

  std::uint64_t goals_served() const;

 private:
  void on_tick(Nanos t);
  // Port: what the Navigator decides, onto the topics.
  void wheels(const WheelSpeeds& w) override;
  void result(const Result& r) override;
  void feedback(const Feedback& f) override;
  std::uint64_t plan(const PlanRequest& r) override;
  std::optional<PlanReply> plan_reply(std::uint64_t seq, Nanos t) override;

  NavigationConfig config_;
  std::atomic<bool> ready_{false};
  mutable std::mutex mutex_;
  std::unique_ptr<Navigator> navigator_;
  std::map<std::string, tiago_msgs::msg::GoalId> started_;  ///< requests the Navigator took, by id
  Measured measured_;
  Nanos pose_stamp_{-1};
  std::optional<sensor_msgs::msg::LaserScan> scan_;  ///< arrived, not yet placed in the world
  /// The latest sweep's returns in the world frame, placed with the pose
  /// of the sweep's own tick (a sweep comes every 10 ticks; the robot moves
  /// on); sweeps_ keeps the earlier ones in the scanner's blind patch.
  SweepMemory sweeps_{Eigen::Vector2d::Zero()};
  std::optional<std::vector<Eigen::Vector2d>> obstacles_;
  std::vector<mapping::Solid> solids_;          ///< the places file's surfaces
  std::unique_ptr<dds::History<nav_msgs::msg::OccupancyGrid>> seen_;  ///< perception's height_map
  Nanos seen_stamp_{-1};                        ///< of the height map seen_points_ come from
  std::vector<Eigen::Vector2d> seen_points_;    ///< its cells that are in the way, world
  std::unique_ptr<dds::LockstepParticipant> lockstep_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::WheelSpeeds>> wheels_pub_;
  std::unique_ptr<dds::PoseSource> pose_source_;
  std::unique_ptr<dds::Subscriber<sensor_msgs::msg::LaserScan>> scan_sub_;
  std::unique_ptr<dds::PlanClient> planner_;
  std::unique_ptr<dds::NavigateLockstepServer> server_;
};

}  // namespace tiago::navigation
