#pragma once
/// @file
/// The base's pose for a robot service: rt/odom, rt/gps and rt/compass
/// folded sample by sample into a robot::PoseFilter, and the newest
/// estimates kept by their stamp. The simulator sends the three of a tick
/// before that tick's clock, so in on_tick(t) the estimate stamped t is
/// here. Ticks are folded in the order of their stamps, whatever order DDS
/// delivers the three topics in, so that a lockstep run repeats; a tick
/// one of whose samples is lost (sensor data is best effort) has no
/// estimate, and the odometry of the next carries its move.

#include "common/clock.hpp"
#include "common/dds/types.hpp"
#include "common/robot/pose_filter.hpp"

#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

namespace tiago::dds {

struct StampedPose {
  Nanos stamp{0};
  robot::PlanarPose pose;
  /// The base's velocity as the odometry reports it (m/s forward, rad/s
  /// counter-clockwise): what the wheels do, not what they were told.
  double linear{0}, angular{0};
};

class PoseSource {
 public:
  PoseSource(Node& node, const robot::RobotDescription& robot);
  ~PoseSource();
  PoseSource(const PoseSource&) = delete;
  PoseSource& operator=(const PoseSource&) = delete;

  /// The newest estimate.
  std::optional<StampedPose> latest() const;
  /// The estimate of the samples stamped `stamp`, while it is among the
  /// newest kept (a second of samples).
  std::optional<robot::PlanarPose> at(Nanos stamp) const;
  /// The newest estimate stamped at or before `t`.
  std::optional<StampedPose> as_of(Nanos t) const;
  /// Whether the three topics each have a publisher.
  bool matched() const;

 private:
  struct Sample {
    std::optional<robot::PlanarPose> odometry;
    double linear{0}, angular{0};
    std::optional<double> x, y, yaw;
  };
  template <class Fill> void offer(Nanos stamp, Fill&& fill);

  mutable std::mutex mutex_;
  robot::PoseFilter filter_;
  std::map<Nanos, Sample> pending_;
  std::deque<StampedPose> estimates_;
  std::unique_ptr<Subscriber<nav_msgs::msg::Odometry>> odom_sub_;
  std::unique_ptr<Subscriber<geometry_msgs::msg::PointStamped>> gps_sub_;
  std::unique_ptr<Subscriber<tiago_msgs::msg::Compass>> compass_sub_;
};

}  // namespace tiago::dds
