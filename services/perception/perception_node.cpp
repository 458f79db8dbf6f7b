#include "services/perception/perception_node.hpp"

#include "common/dds/conversions.hpp"
#include "common/dds/sim_clock.hpp"
#include "common/logging.hpp"
#include "common/robot/robot_description.hpp"
#include "services/perception/robot_body.hpp"
#include "services/perception/snapshot.hpp"

#include <cstring>
#include <filesystem>

namespace tiago::perception {

using dds::Qos;

namespace {

/// Each class's tracking gate: what is seen of part of one of its objects
/// lies up to its half length from its centre.
std::vector<double> class_gates(const std::vector<ColourClass>& classes) {
  std::vector<double> gates;
  for (const auto& c : classes) gates.push_back(c.half_length);
  return gates;
}

}  // namespace

PerceptionNode::PerceptionNode(dds::Node& node, const PerceptionConfig& config)
    : config_(config),
      kinematics_(robot::load_robot(config.robot.empty() ? robot::default_robot_file()
                                                         : std::filesystem::path(config.robot))),
      tracker_(config.track_gate, config.forget_after, class_gates(config.classes)),
      height_map_(config.height_map) {
  detections_pub_ = node.publisher<tiago_msgs::msg::Detections>("detections", Qos::latched());
  height_map_pub_ = node.publisher<nav_msgs::msg::OccupancyGrid>("height_map", Qos::latched());
  auto keep = [this](auto& slot) {
    return [this, &slot](const auto& m) {
      std::lock_guard lock(mutex_);
      slot = m;
    };
  };
  rgb_sub_ = node.subscribe<sensor_msgs::msg::Image>("head_camera/rgb", Qos::sensor(1), keep(rgb_));
  depth_sub_ = node.subscribe<sensor_msgs::msg::Image>("head_camera/depth", Qos::sensor(1), keep(depth_));
  info_sub_ = node.subscribe<sensor_msgs::msg::CameraInfo>("head_camera/info", Qos::sensor(1), keep(info_));
  joints_sub_ = node.subscribe<sensor_msgs::msg::JointState>("joint_states", Qos::sensor(), keep(joints_));
  pose_source_ = std::make_unique<dds::PoseSource>(node, kinematics_.description());
  lockstep_ = std::make_unique<dds::LockstepParticipant>(
      node, node.name(), [this](Nanos t) { on_tick(t); }, config.lockstep, [this] {
        return ready_ && rgb_sub_->matched() > 0 && depth_sub_->matched() > 0 && joints_sub_->matched() > 0 &&
               pose_source_->matched();
      });
  ready_ = true;
}

PerceptionNode::~PerceptionNode() {
  ready_ = false;
  lockstep_.reset();
}

std::uint64_t PerceptionNode::frames() const {
  std::lock_guard lock(mutex_);
  return frames_;
}

std::optional<Eigen::Isometry3d> PerceptionNode::camera_pose_locked(Nanos t, const robot::PlanarPose& base) const {
  // The joints of the frame's own tick (the simulator sends them before the
  // clock): a head moving between ticks would misplace it.
  if (!joints_ || dds::from_msg(joints_->header().stamp()) != t) return std::nullopt;
  const auto q = kinematics_.with_positions(joints_->name(), joints_->position(), kinematics_.neutral());
  return kinematics_.base_link_in_world(base.x, base.y, base.yaw) *
         kinematics_.pose(kinematics_.description().camera.frame, q);
}

void PerceptionNode::write_snapshot_locked(Nanos t, std::size_t first_new, const std::vector<Observation>& seen) {
  std::string labels;
  for (std::size_t i = first_new; i < tracker_.tracks().size(); ++i)
    labels += (labels.empty() ? "" : "+") + config_.classes[tracker_.tracks()[i].class_index].label;
  const auto path =
      std::filesystem::path(config_.snapshot_dir) / fmt::format("detection_{:06.1f}s_{}.png", to_seconds(t), labels);
  try {
    std::filesystem::create_directories(config_.snapshot_dir);
    write_snapshot(path, {static_cast<int>(rgb_->width()), static_cast<int>(rgb_->height()), rgb_->data().data()},
                   seen, config_.classes);
    log::info("perception: wrote {}", path.string());
  } catch (const std::exception& e) {
    log::warn("perception: no snapshot: {}", e.what());
  }
}

void PerceptionNode::update_height_map_locked(Nanos t, const float* depth, const CameraModel& camera,
                                              const robot::PlanarPose& base, const std::vector<Observation>& seen) {
  // The same pose and joints as the camera's (camera_pose_locked checked their tick).
  const auto q = kinematics_.with_positions(joints_->name(), joints_->position(), kinematics_.neutral());
  const auto& c = config_.height_map;
  // The jars this frame saw (their points moved with its pose error) and
  // the jars tracked: the scene holds each as a column of its own.
  std::vector<Column> jars;
  const auto add = [&](std::size_t class_index, const Eigen::Vector3d& p) {
    const auto& k = config_.classes[class_index];
    if (k.cylinder) jars.push_back({p.head<2>(), k.radius + c.object_margin, p.z() + k.height / 2 + c.object_margin});
  };
  for (const auto& o : seen) add(o.class_index, o.position);
  for (const auto& tr : tracker_.tracks()) add(tr.class_index, tr.position);
  height_map_.integrate(depth, camera,
                        robot_body(kinematics_, q, base.x, base.y, base.yaw,
                                   c.body_margin, c.load_radius),
                        jars);
  // Due by simulation time only, on a tick that brought a frame: the same
  // frames and the same publications in every lockstep run.
  const auto period =
      std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(config_.height_map.publish_period));
  if (height_map_published_ && t - *height_map_published_ < period) return;
  height_map_published_ = t;
  height_map_pub_->publish(dds::to_msg(height_map_.centimetres(), t));
}

void PerceptionNode::on_tick(Nanos t) {
  if (!ready_) return;
  std::lock_guard lock(mutex_);
  if (!rgb_ || !depth_ || !info_ || dds::from_msg(rgb_->header().stamp()) != t ||
      dds::from_msg(depth_->header().stamp()) != t)
    return;
  const auto& rgb = *rgb_;
  const auto& depth = *depth_;
  const int w = static_cast<int>(rgb.width()), h = static_cast<int>(rgb.height());
  if (rgb.encoding() != "rgb8" || depth.encoding() != "32FC1" || static_cast<int>(depth.width()) != w ||
      static_cast<int>(depth.height()) != h || rgb.data().size() < static_cast<std::size_t>(3 * w * h) ||
      depth.data().size() < static_cast<std::size_t>(4 * w * h)) {
    log::warn("perception: ignored a frame: expected rgb8 and 32FC1 of one size");
    rgb_.reset();
    return;
  }
  // The pose of the frame's own tick, as the joints.
  const auto base = pose_source_->at(t);
  const auto pose = base ? camera_pose_locked(t, *base) : std::nullopt;
  if (!pose) {
    log::warn("perception: no pose or joints of the frame's tick {} ms: frame left out", t.count() / 1'000'000);
    rgb_.reset();
    return;
  }
  CameraModel camera;
  camera.width = w;
  camera.height = h;
  camera.fx = info_->k()[0];
  camera.cx = info_->k()[2];
  camera.fy = info_->k()[4];
  camera.cy = info_->k()[5];
  camera.depth_min = kinematics_.description().camera.depth_min;
  camera.depth_max = kinematics_.description().camera.depth_max;
  camera.camera_in_world = *pose;
  std::vector<float> z(static_cast<std::size_t>(w * h));
  std::memcpy(z.data(), depth.data().data(), z.size() * sizeof(float));
  std::vector<Observation> seen;
  for (const auto& b : segment({w, h, rgb.data().data()}, config_.classes))
    if (auto o = locate(b, config_.classes[b.class_index], z.data(), camera)) seen.push_back(*o);
  const std::size_t before = tracker_.tracks().size();
  const auto forgotten = tracker_.update(seen, to_seconds(t), [&](const Eigen::Vector3d& p) {
    return sees_through(z.data(), camera, p, config_.empty_beyond);
  });
  for (const auto& tr : forgotten)
    log::info("perception: forgot '{}' at ({:.3f}, {:.3f}, {:.3f}): seen through in {} images running",
              config_.classes[tr.class_index].label, tr.position.x(), tr.position.y(), tr.position.z(), tr.misses);
  update_height_map_locked(t, z.data(), camera, *base, seen);
  ++frames_;
  if (tracker_.tracks().size() > before && !config_.snapshot_dir.empty()) write_snapshot_locked(t, before, seen);
  rgb_.reset();

  tiago_msgs::msg::Detections out;
  out.header(dds::header(t, "world"));
  for (std::size_t i = 0; i < tracker_.tracks().size(); ++i) {
    const auto& tr = tracker_.tracks()[i];
    const auto& c = config_.classes[tr.class_index];
    tiago_msgs::msg::Detection d;
    d.object_class(c.object_class);
    d.label(c.label);
    d.position().x(tr.position.x());
    d.position().y(tr.position.y());
    d.position().z(tr.position.z());
    d.position_sigma(tr.sigma);
    d.box().x_offset(static_cast<std::uint32_t>(tr.box.x));
    d.box().y_offset(static_cast<std::uint32_t>(tr.box.y));
    d.box().width(static_cast<std::uint32_t>(tr.box.width));
    d.box().height(static_cast<std::uint32_t>(tr.box.height));
    d.sightings(tr.sightings);
    d.track_id(tr.id);
    out.detections().push_back(d);
    if (i >= before)
      log::info("perception: new {} '{}' at ({:.3f}, {:.3f}, {:.3f}) +- {:.3f} m", c.object_class, c.label,
                tr.position.x(), tr.position.y(), tr.position.z(), tr.sigma);
  }
  detections_pub_->publish(out);
}

}  // namespace tiago::perception
