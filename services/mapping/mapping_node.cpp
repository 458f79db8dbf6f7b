#include "services/mapping/mapping_node.hpp"

#include "common/config.hpp"
#include "common/dds/conversions.hpp"
#include "common/dds/sim_clock.hpp"
#include "common/logging.hpp"
#include "common/places/places.hpp"
#include "common/robot/kinematics.hpp"
#include "common/robot/robot_description.hpp"
#include "services/mapping/map_io.hpp"
#include "services/mapping/scan_msg.hpp"

#include <cmath>
#include <filesystem>

namespace tiago::mapping {

namespace {

MapperConfig mapper_config(const MappingConfig& c, const robot::RobotDescription& robot, const Pose2& lidar) {
  MapperConfig m;
  m.resolution = c.resolution;
  m.min = {c.min[0], c.min[1]};
  m.max = {c.max[0], c.max[1]};
  m.grow = c.grow;
  // The footprint seen from the lidar: readings that end in it are the
  // robot itself (an arm hanging low, say).
  m.body_centre = {-lidar.x, -lidar.y};
  m.body_radius = robot.base.footprint_radius + 0.02;
  return m;
}

Pose2 lidar_mount(const robot::RobotDescription& robot) {
  const robot::Kinematics k(robot);
  const Eigen::Isometry3d t = k.pose(robot.lidar.frame, k.neutral());
  const Eigen::Vector3d x = t.linear().col(0);
  return {t.translation().x(), t.translation().y(), std::atan2(x.y(), x.x())};
}

std::filesystem::path cspace_path(const std::string& yaml) {
  std::filesystem::path p(yaml);
  return p.parent_path() / (p.stem().string() + "_cspace.yaml");
}

}  // namespace

MappingNode::MappingNode(dds::Node& node, const MappingConfig& config)
    : MappingNode(node, config,
                  robot::load_robot(config.robot.empty() ? robot::default_robot_file()
                                                         : std::filesystem::path(config.robot))) {}

MappingNode::MappingNode(dds::Node& node, const MappingConfig& config, const robot::RobotDescription& robot)
    : config_(config), lidar_in_base_(lidar_mount(robot)), mapper_(mapper_config(config, robot, lidar_in_base_)) {
  inflation_.robot_radius = robot.base.footprint_radius;
  inflation_.margin = config.margin;
  inflation_.pass_margin = config.pass_margin;
  inflation_.cost_radius = config.cost_radius;
  inflation_.cost_scaling = config.cost_scaling;
  inflation_.unknown_is_obstacle = config.unknown_is_obstacle;
  for (const auto& s : places::load_places(config.places.empty() ? places::default_places_file()
                                                                 : std::filesystem::path(config.places))
                           .surfaces)
    solids_.push_back({s.lo(), s.hi()});
  if (!config.load.empty()) {
    const auto map = load_map(config.load);
    // A map of another resolution would be read cell for cell at this one:
    // a room of another size (a saved map's IoU fell from 0.94 to 0.33).
    if (std::abs(map.info.resolution - config.resolution) > 1e-9 * config.resolution)
      throw config::ConfigError(config.load, "resolution",
                                fmt::format("{} m per cell, but mapping is configured for {} m per cell (its "
                                            "`resolution`): save the map again at that resolution, or configure "
                                            "mapping for the map's",
                                            map.info.resolution, config.resolution));
    mapper_.seed(map);
    log::info("mapping: starting from {} ({} x {} cells)", config.load, mapper_.info().width, mapper_.info().height);
  }
  using dds::Qos;
  map_pub_ = node.publisher<nav_msgs::msg::OccupancyGrid>("map", Qos::latched());
  cspace_pub_ = node.publisher<nav_msgs::msg::OccupancyGrid>("cspace", Qos::latched());
  scan_sub_ = node.subscribe<sensor_msgs::msg::LaserScan>("scan", Qos::sensor(), [this](const auto& m) {
    std::lock_guard lock(mutex_);
    scan_ = m;
  });
  // Published every 0.5 s: kSettled and one period, and one to spare.
  seen_ = std::make_unique<dds::History<nav_msgs::msg::OccupancyGrid>>(node, "height_map", Qos::latched(), 4);
  pose_source_ = std::make_unique<dds::PoseSource>(node, robot);
  lockstep_ = std::make_unique<dds::LockstepParticipant>(
      node, node.name(), [this](Nanos t) { on_tick(t); }, config.lockstep,
      [this] { return scan_sub_->matched() > 0 && pose_source_->matched(); });
}

MappingNode::~MappingNode() {
  lockstep_.reset();
  if (!config_.save.empty()) {
    try {
      save(config_.save);
    } catch (const std::exception& e) {
      log::error("mapping: could not save the map: {}", e.what());
    }
  }
}

void MappingNode::on_tick(Nanos t) {
  bool publish_now = false, save_now = false;
  {
    std::lock_guard lock(mutex_);
    now_ = t;
    // The scan of this tick and the pose of this tick: the simulator sends
    // the scan before the pose, so both are here only once the clock is.
    if (scan_) {
      const Nanos ts = dds::from_msg(scan_->header().stamp());
      if (const auto base = pose_source_->at(ts)) {
        const double c = std::cos(base->yaw), s = std::sin(base->yaw);
        const Pose2 lidar{base->x + c * lidar_in_base_.x - s * lidar_in_base_.y,
                          base->y + s * lidar_in_base_.x + c * lidar_in_base_.y, base->yaw + lidar_in_base_.yaw};
        mapper_.integrate(lidar, to_scan(*scan_));
        mapper_.observe_free_disc({base->x, base->y}, inflation_.robot_radius);
      } else if (ts == t && stale_scans_++ == 0) {
        // A pose sample of this tick was lost (sensor data is best effort).
        // (An older scan is the one of time 0, sent while every participant
        // had acknowledged time 0 already: it is never ticked, every run.)
        log::warn("mapping: a scan had no pose of its own tick and was left out; this run may not repeat");
      }
      scan_.reset();
    }
    publish_now = t - last_publish_ >= std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(config_.publish_period));
    save_now = !config_.save.empty() && config_.save_period > 0 &&
               t - last_save_ >= std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(config_.save_period));
  }
  if (publish_now) publish();
  if (save_now) {
    // A save that fails (a full disk, a folder removed) is no reason to
    // stop mapping: the next one may succeed, and the map is still served.
    try {
      save(config_.save);
    } catch (const std::exception& e) {
      log::error("mapping: could not save the map: {}", e.what());
    }
    std::lock_guard lock(mutex_);
    last_save_ = t;
  }
}

void MappingNode::publish() {
  grid::OccupancyGrid map;
  Nanos t;
  {
    std::lock_guard lock(mutex_);
    map = mapper_.occupancy();
    t = now_;
    last_publish_ = t;
  }
  const auto seen = seen_->settled(t);
  const auto cs = cspace_of(map, seen ? &*seen : nullptr);
  map_pub_->publish(dds::to_msg(map, t));
  cspace_pub_->publish(dds::to_msg(cs, t));
}

grid::OccupancyGrid MappingNode::cspace_of(const grid::OccupancyGrid& map,
                                           const nav_msgs::msg::OccupancyGrid* seen) const {
  auto solid = with_solids(map, solids_);
  if (seen) {
    const auto g = dds::from_msg(*seen);
    solid = with_seen(std::move(solid), g.info, g.data, solids_, config_.seen_layer);
  }
  return inflate(solid, inflation_);
}

void MappingNode::save(const std::string& yaml_path) {
  grid::OccupancyGrid map;
  Nanos t;
  {
    std::lock_guard lock(mutex_);
    map = mapper_.occupancy();
    t = now_;
  }
  const auto seen = seen_->settled(t);
  save_map(map, yaml_path);
  save_map(cspace_of(map, seen ? &*seen : nullptr), cspace_path(yaml_path));
  log::info("mapping: saved {} and {} ({} scans)", yaml_path, cspace_path(yaml_path).string(), scans_integrated());
}

std::uint64_t MappingNode::scans_integrated() const {
  std::lock_guard lock(mutex_);
  return mapper_.scans_integrated();
}

}  // namespace tiago::mapping
