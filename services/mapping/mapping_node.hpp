#pragma once
/// @file
/// tiago_mapping's DDS adapter: scans and the robot's pose (odom, gps, compass)
/// in, the occupancy grid and the configuration space out on `map` and
/// `cspace` (latched, at most once per `publish_period` of simulation time),
/// and the map on disk in map_server format when asked to. The map is the
/// lidar's; in the cspace the places file's surfaces are solid too (the
/// lidar's plane passes under a worktop's overhang and a table's top), and
/// so is what the head camera saw standing on the floor (perception's
/// `height_map`, as it was kSettled before the tick: a chair's seat).

#include "common/dds/lockstep.hpp"
#include "common/dds/node.hpp"
#include "common/dds/pose_source.hpp"
#include "common/dds/stamped_history.hpp"
#include "common/dds/types.hpp"
#include "common/robot/robot_description.hpp"
#include "services/mapping/cspace.hpp"
#include "services/mapping/mapping_config.hpp"
#include "services/mapping/occupancy_mapper.hpp"

#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace tiago::mapping {


class MappingNode {
 public:
  /// @throws tiago::config::ConfigError for a bad robot file or map file.
  MappingNode(dds::Node& node, const MappingConfig& config);
  /// Saves the map if `save` is set.
  ~MappingNode();

  /// Publishes map and cspace now, and saves if `save` is set.
  void publish();
  /// Writes the map (and `<stem>_cspace.yaml` beside it) now.
  void save(const std::string& yaml_path);

  std::uint64_t scans_integrated() const;

 private:
  MappingNode(dds::Node& node, const MappingConfig& config, const robot::RobotDescription& robot);
  void on_tick(Nanos t);

  /// The map's configuration space, the places file's surfaces and what
  /// the camera saw (`seen`, perception's height_map; may be null) solid.
  grid::OccupancyGrid cspace_of(const grid::OccupancyGrid& map, const nav_msgs::msg::OccupancyGrid* seen) const;

  MappingConfig config_;
  InflationConfig inflation_;
  std::vector<Solid> solids_;  ///< the places file's surfaces
  Pose2 lidar_in_base_;  ///< the lidar's mounting in the base frame
  mutable std::mutex mutex_;
  OccupancyMapper mapper_;
  std::optional<sensor_msgs::msg::LaserScan> scan_;
  Nanos last_publish_{-1'000'000'000'000};
  Nanos last_save_{0};
  Nanos now_{0};
  std::uint64_t stale_scans_{0};
  std::unique_ptr<dds::Publisher<nav_msgs::msg::OccupancyGrid>> map_pub_, cspace_pub_;
  std::unique_ptr<dds::Subscriber<sensor_msgs::msg::LaserScan>> scan_sub_;
  std::unique_ptr<dds::History<nav_msgs::msg::OccupancyGrid>> seen_;  ///< perception's height_map
  std::unique_ptr<dds::PoseSource> pose_source_;
  std::unique_ptr<dds::LockstepParticipant> lockstep_;  // last: ticks may come at once
};

}  // namespace tiago::mapping
