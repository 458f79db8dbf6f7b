#pragma once
/// @file
/// tiago_perception's DDS adapter: on each tick that brought a head camera
/// frame, places the camera from the robot's own pose (odom, gps, compass) and
/// joints (joint_states) through the robot description, segments the image,
/// locates the blobs with the depth image, folds them into the tracks and
/// publishes every track on `detections`. The same depth frames build the
/// height map (height_map.hpp), published on `height_map` (latched) at most
/// every height_map.publish_period s of simulation time.

#include "common/dds/lockstep.hpp"
#include "common/dds/node.hpp"
#include "common/dds/pose_source.hpp"
#include "common/robot/kinematics.hpp"
#include "services/perception/height_map.hpp"
#include "services/perception/perception_config.hpp"
#include "services/perception/tracker.hpp"

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>

namespace tiago::perception {

class PerceptionNode {
 public:
  PerceptionNode(dds::Node& node, const PerceptionConfig& config);
  ~PerceptionNode();

  /// Camera frames looked at so far.
  std::uint64_t frames() const;

 private:
  void on_tick(Nanos t);
  std::optional<Eigen::Isometry3d> camera_pose_locked(Nanos t, const robot::PlanarPose& base) const;
  void write_snapshot_locked(Nanos t, std::size_t first_new, const std::vector<Observation>& seen);
  void update_height_map_locked(Nanos t, const float* depth, const CameraModel& camera, const robot::PlanarPose& base,
                                const std::vector<Observation>& seen);

  PerceptionConfig config_;
  robot::Kinematics kinematics_;
  std::atomic<bool> ready_{false};
  mutable std::mutex mutex_;
  Tracker tracker_;
  std::uint64_t frames_{0};
  HeightMap height_map_;
  std::optional<Nanos> height_map_published_;  ///< simulation time of the last publication
  std::optional<sensor_msgs::msg::Image> rgb_, depth_;
  std::optional<sensor_msgs::msg::CameraInfo> info_;
  std::optional<sensor_msgs::msg::JointState> joints_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::Detections>> detections_pub_;
  std::unique_ptr<dds::Publisher<nav_msgs::msg::OccupancyGrid>> height_map_pub_;
  std::unique_ptr<dds::Subscriber<sensor_msgs::msg::Image>> rgb_sub_, depth_sub_;
  std::unique_ptr<dds::Subscriber<sensor_msgs::msg::CameraInfo>> info_sub_;
  std::unique_ptr<dds::Subscriber<sensor_msgs::msg::JointState>> joints_sub_;
  std::unique_ptr<dds::PoseSource> pose_source_;
  std::unique_ptr<dds::LockstepParticipant> lockstep_;
};

}  // namespace tiago::perception
