#include "simulator/sim_node.hpp"

#include "common/config.hpp"
#include "common/dds/conversions.hpp"
#include "common/dds/sim_clock.hpp"
#include "common/logging.hpp"
#include "common/shutdown.hpp"

#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstring>
#include <thread>

namespace tiago::sim {
namespace {

using Steady = std::chrono::steady_clock;
using dds::header;

double seconds_since(Steady::time_point t0) { return std::chrono::duration<double>(Steady::now() - t0).count(); }

geometry_msgs::msg::Pose to_pose(const Eigen::Isometry3d& T) {
  geometry_msgs::msg::Pose p;
  p.position().x(T.translation().x());
  p.position().y(T.translation().y());
  p.position().z(T.translation().z());
  const Eigen::Quaterniond q(T.linear());
  p.orientation().x(q.x());
  p.orientation().y(q.y());
  p.orientation().z(q.z());
  p.orientation().w(q.w());
  return p;
}

World load_world_of(const SimNodeConfig& config) {
  return load_world(config.world.empty() ? default_world_file() : std::filesystem::path(config.world));
}

}  // namespace

SimulationOptions options_of(const SimNodeConfig& config) {
  // "world": as the world file says (the variants turn it on from level 2).
  const bool noise = config.sensor_noise == "on" ||
                     (config.sensor_noise == "world" && load_world_of(config).sensor_noise);
  return SimulationOptions{noise, config.lidar_noise, config.seed, config.command_timeout};
}

template <class V> void SimNodeConfig::visit(V& v) {
  v("world", world);
  v("robot", robot);
  v("mode", mode, config::OneOf{{"lockstep", "realtime"}});
  v("control_period", control_period, config::Range{1e-4, 0.1});
  v("real_time_factor", real_time_factor, config::Range{0.01, 1000});
  v("ack_timeout", ack_timeout, config::Range{0.05, 600});
  v("duration", duration, config::AtLeast{0});
  v("wait_for", wait_for, config::Range{0, 64});
  v("wait_timeout", wait_timeout, config::Range{0, 3600});
  v("camera", camera);
  v("sensor_noise", sensor_noise, config::OneOf{{"world", "on", "off"}});
  v("lidar_noise", lidar_noise, config::Range{0, 1});
  v("seed", seed);
  v("command_timeout", command_timeout, config::Range{0, 60});
  v("snapshot_dir", snapshot_dir);
  v("stop_on_leave", stop_on_leave);
}

SimNodeConfig load_sim_config(const std::string& path) { return config::load<SimNodeConfig>(path); }

SimNode::SimNode(dds::Node& node, const SimNodeConfig& config)
    : node_(node),
      config_(config),
      sim_(load_world_of(config),
           robot::load_robot(config.robot.empty() ? robot::default_robot_file() : std::filesystem::path(config.robot)),
           options_of(config)) {
  using dds::Qos;
  const auto& d = sim_.description();
  if (sim_.options().sensor_noise)
    log::info("sim: sensor noise on (seed {}): gps {} m, compass {} rad, wheel odometry {} %, lidar {} m with {} % "
              "dropouts, depth {} + {} (z - {})^2 m",
              config.seed, d.localisation.gps_sigma, d.localisation.compass_sigma, 100 * d.localisation.odometry_sigma,
              config.lidar_noise > 0 ? config.lidar_noise : d.lidar.noise_sigma, 100 * d.lidar.dropout,
              d.camera.depth_noise_base, d.camera.depth_noise_quadratic, d.camera.depth_noise_offset);
  else
    log::info("sim: sensor noise off{}", config.lidar_noise > 0 ? fmt::format(" (lidar {} m)", config.lidar_noise) : "");
  // Latched: a participant that starts again (compose restarts one that
  // died) gets the tick the simulator holds for it at once, and answers it.
  clock_pub_ = node.publisher<rosgraph_msgs::msg::Clock>("clock", Qos::latched());
  scan_pub_ = node.publisher<sensor_msgs::msg::LaserScan>("scan", Qos::sensor());
  gps_pub_ = node.publisher<geometry_msgs::msg::PointStamped>("gps", Qos::sensor());
  compass_pub_ = node.publisher<tiago_msgs::msg::Compass>("compass", Qos::sensor());
  odom_pub_ = node.publisher<nav_msgs::msg::Odometry>("odom", Qos::sensor());
  joints_pub_ = node.publisher<sensor_msgs::msg::JointState>("joint_states", Qos::sensor());
  gripper_pub_ = node.publisher<tiago_msgs::msg::GripperState>("gripper/state", Qos::reliable(5));
  rgb_pub_ = node.publisher<sensor_msgs::msg::Image>("head_camera/rgb", Qos::sensor(1));
  depth_pub_ = node.publisher<sensor_msgs::msg::Image>("head_camera/depth", Qos::sensor(1));
  info_pub_ = node.publisher<sensor_msgs::msg::CameraInfo>("head_camera/info", Qos::sensor(1));
  truth_pub_ = node.publisher<tiago_msgs::msg::GroundTruth>("sim/ground_truth", Qos::reliable(5));
  contacts_pub_ = node.publisher<tiago_msgs::msg::Contacts>("sim/contacts", Qos::reliable(100));

  wheels_sub_ = node.subscribe<tiago_msgs::msg::WheelSpeeds>("cmd/wheels", Qos::reliable(), [this](const auto& m) {
    std::lock_guard lock(mutex_);
    wheels_ = m;
  });
  joints_sub_ = node.subscribe<tiago_msgs::msg::JointCommand>("cmd/joints", Qos::reliable(), [this](const auto& m) {
    std::lock_guard lock(mutex_);
    joint_cmds_.push_back(m);
  });
  gripper_sub_ = node.subscribe<tiago_msgs::msg::GripperCommand>("cmd/gripper", Qos::reliable(),
                                                                 [this](const auto& m) {
                                                                   std::lock_guard lock(mutex_);
                                                                   gripper_cmd_ = m;
                                                                 });
  ack_sub_ = node.subscribe<tiago_msgs::msg::ClockAck>("clock_ack", Qos::reliable(50),
                                                       [this](const auto& m) { on_ack(m); });
  // For the pictures only: the planner's paths, drawn on the spectator view.
  if (!config_.snapshot_dir.empty())
    path_sub_ = node.subscribe<nav_msgs::msg::Path>("path", Qos::latched(), [this](const nav_msgs::msg::Path& m) {
      std::vector<Eigen::Vector2d> points;
      for (const auto& p : m.poses()) points.emplace_back(p.pose().position().x(), p.pose().position().y());
      std::lock_guard lock(paths_mutex_);
      if (planned_.size() < kMaxPlannedPaths) planned_.push_back(std::move(points));
    });
}

bool SimNode::stopping() const {
  std::lock_guard lock(mutex_);
  return stop_;
}

std::size_t SimNode::synchronous_participants() const {
  std::lock_guard lock(mutex_);
  return participants_.size();
}

void SimNode::on_ack(const tiago_msgs::msg::ClockAck& ack) {
  {
    std::lock_guard lock(mutex_);
    if (ack.leaving()) {
      const bool was_in = participants_.erase(ack.participant()) > 0;
      if (was_in) log::info("sim: '{}' left lockstep", ack.participant());
      if (was_in && config_.stop_on_leave && !stop_) {
        log::info("sim: stopping, as '{}' left (stop_on_leave)", ack.participant());
        stop_ = true;
      }
    } else {
      auto [it, added] = participants_.try_emplace(ack.participant());
      if (added) log::info("sim: '{}' joined lockstep", ack.participant());
      it->second.acked = std::max(it->second.acked, dds::from_msg(ack.stamp()));
      it->second.last_heard = Steady::now();
    }
  }
  acked_.notify_all();
}

bool SimNode::wait_for_acks(Nanos stamp) {
  const auto t0 = Steady::now();
  std::unique_lock lock(mutex_);
  while (!shutdown::requested() && !stop_) {
    bool all = true;
    const auto now = Steady::now();
    for (auto it = participants_.begin(); it != participants_.end();) {
      if (it->second.acked >= stamp) {
        ++it;
        continue;
      }
      // Silent since this tick went out or since it was last heard, if later:
      // a peer that acknowledged the previous tick while another took long
      // over it has had no tick to answer meanwhile.
      if (std::chrono::duration<double>(now - std::max(t0, it->second.last_heard)).count() > config_.ack_timeout) {
        log::warn("sim: '{}' sent no acknowledgement for {} s: dropped from lockstep", it->first, config_.ack_timeout);
        ++stats_.dropped_participants;
        it = participants_.erase(it);
        continue;
      }
      all = false;
      ++it;
    }
    if (all) break;
    acked_.wait_for(lock, std::chrono::milliseconds(20));
  }
  stats_.wait_s += seconds_since(t0);
  return !shutdown::requested() && !stop_;
}

void SimNode::apply_commands() {
  std::optional<tiago_msgs::msg::WheelSpeeds> wheels;
  std::vector<tiago_msgs::msg::JointCommand> joints;
  std::optional<tiago_msgs::msg::GripperCommand> gripper;
  {
    std::lock_guard lock(mutex_);
    wheels.swap(wheels_);
    joints.swap(joint_cmds_);
    gripper.swap(gripper_cmd_);
  }
  auto report = [&](const char* topic, const std::optional<std::string>& why) {
    if (!why) return;
    ++stats_.rejected_commands;
    log::warn("sim: rejected {}: {}", topic, *why);
  };
  if (wheels) report("cmd/wheels", sim_.command_wheels(wheels->left(), wheels->right()));
  for (const auto& j : joints) report("cmd/joints", sim_.command_joints(j.name(), j.position(), j.max_velocity()));
  if (gripper) report("cmd/gripper", sim_.command_gripper(gripper->position(), gripper->max_force()));
}

void SimNode::publish_tick(bool lidar_due, bool camera_due, bool truth_due) {
  // Publishing's share is all of this but the ray casting.
  const auto start = Steady::now();
  const double casting_before = stats_.lidar_s + stats_.camera_s;
  const Nanos t = sim_.time_ns();
  if (lidar_due) {
    const auto t0 = Steady::now();
    const auto& spec = sim_.description().lidar;
    sensor_msgs::msg::LaserScan scan;
    scan.header(header(t, spec.frame));
    scan.angle_min(static_cast<float>(-spec.field_of_view / 2));
    scan.angle_max(static_cast<float>(spec.field_of_view / 2));
    scan.angle_increment(static_cast<float>(spec.field_of_view / (spec.beams - 1)));
    scan.scan_time(static_cast<float>(1.0 / spec.rate));
    scan.range_min(static_cast<float>(spec.range_min));
    scan.range_max(static_cast<float>(spec.range_max));
    scan.ranges(sim_.lidar_scan());
    stats_.lidar_s += seconds_since(t0);
    scan_pub_->publish(scan);
  }
  if (lidar_due || truth_due) {
    tiago_msgs::msg::GroundTruth truth;
    truth.header(header(t, "world"));
    truth.robot(to_pose(sim_.base_footprint()));
    for (const auto& o : sim_.objects()) {
      tiago_msgs::msg::ObjectPose op;
      op.name(o.name);
      op.pose(to_pose(o.pose));
      truth.objects().push_back(op);
    }
    truth.collisions(sim_.collisions());
    truth.held(sim_.held_jar() ? sim_.world().jars[*sim_.held_jar()].name : std::string());
    truth_pub_->publish(truth);
  }
  if (camera_due) {
    const auto t0 = Steady::now();
    const auto img = sim_.camera_image();
    stats_.camera_s += seconds_since(t0);
    const auto& spec = sim_.description().camera;
    const auto frame = spec.frame + "_optical";
    sensor_msgs::msg::Image rgb;
    rgb.header(header(t, frame));
    rgb.width(static_cast<uint32_t>(img.width));
    rgb.height(static_cast<uint32_t>(img.height));
    rgb.encoding("rgb8");
    rgb.step(static_cast<uint32_t>(img.width * 3));
    rgb.data(img.rgb);
    rgb_pub_->publish(rgb);
    sensor_msgs::msg::Image depth;
    depth.header(rgb.header());
    depth.width(rgb.width());
    depth.height(rgb.height());
    depth.encoding("32FC1");
    depth.step(static_cast<uint32_t>(img.width * 4));
    depth.data().resize(img.depth.size() * 4);
    std::memcpy(depth.data().data(), img.depth.data(), depth.data().size());
    depth_pub_->publish(depth);
    const auto p = pinhole(spec);
    sensor_msgs::msg::CameraInfo info;
    info.header(rgb.header());
    info.width(rgb.width());
    info.height(rgb.height());
    info.distortion_model("plumb_bob");
    info.d({0, 0, 0, 0, 0});
    info.k({p.fx, 0, p.cx, 0, p.fy, p.cy, 0, 0, 1});
    info.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
    info.p({p.fx, 0, p.cx, 0, 0, p.fy, p.cy, 0, 0, 0, 1, 0});
    info_pub_->publish(info);
  }
  if (const auto& events = sim_.contacts(); events.size() > contacts_published_) {
    tiago_msgs::msg::Contacts m;
    m.header(header(t, "world"));
    for (std::size_t i = contacts_published_; i < events.size(); ++i) {
      tiago_msgs::msg::Contact c;
      c.stamp(dds::to_msg(Nanos{std::llround(events[i].time_s * 1e9)}));
      c.robot_part(events[i].robot_part);
      c.other(events[i].other);
      c.position().x(events[i].where.x());
      c.position().y(events[i].where.y());
      c.position().z(events[i].where.z());
      m.contacts().push_back(c);
    }
    m.total(static_cast<std::uint32_t>(events.size()));
    contacts_pub_->publish(m);
    contacts_published_ = events.size();
  }
  const Pose2 measured = sim_.measured_pose();
  geometry_msgs::msg::PointStamped gps;
  gps.header(header(t, "world"));
  gps.point().x(measured.x);
  gps.point().y(measured.y);
  gps_pub_->publish(gps);
  tiago_msgs::msg::Compass compass;
  compass.header(header(t, "world"));
  compass.yaw(measured.yaw);
  compass_pub_->publish(compass);
  const Pose2& wheels = sim_.odometry();
  nav_msgs::msg::Odometry odom;
  odom.header(header(t, "odom"));
  odom.child_frame_id("base_link");
  odom.pose().pose().position().x(wheels.x);
  odom.pose().pose().position().y(wheels.y);
  odom.pose().pose().orientation().z(std::sin(wheels.yaw / 2));
  odom.pose().pose().orientation().w(std::cos(wheels.yaw / 2));
  odom.twist().twist().linear().x(sim_.base().linear_velocity());
  odom.twist().twist().angular().z(sim_.base().angular_velocity());
  odom_pub_->publish(odom);

  sensor_msgs::msg::JointState js;
  js.header(header(t, "base_link"));
  js.name(sim_.kinematics().joint_names());
  const auto& q = sim_.joints().positions();
  const auto& qd = sim_.joints().velocities();
  js.position(std::vector<double>(q.data(), q.data() + q.size()));
  js.velocity(std::vector<double>(qd.data(), qd.data() + qd.size()));
  const Eigen::VectorXd effort = sim_.joint_efforts();
  js.effort(std::vector<double>(effort.data(), effort.data() + effort.size()));
  joints_pub_->publish(js);

  const auto& fingers = sim_.description().gripper.finger_joints;
  if (fingers.size() == 2) {
    tiago_msgs::msg::GripperState gs;
    gs.header(header(t, "gripper_link"));
    gs.left_position(q[sim_.kinematics().joint_index(fingers[0])]);
    gs.right_position(q[sim_.kinematics().joint_index(fingers[1])]);
    const auto [fl, fr] = sim_.finger_forces();
    gs.left_force(fl);
    gs.right_force(fr);
    gripper_pub_->publish(gs);
  }
  rosgraph_msgs::msg::Clock clock;
  clock.clock(dds::to_msg(t));
  clock_pub_->publish(clock);
  stats_.publish_s += seconds_since(start) - (stats_.lidar_s + stats_.camera_s - casting_before);
}

void SimNode::write_snapshots(const std::string& when) {
  if (config_.snapshot_dir.empty()) return;
  std::filesystem::create_directories(config_.snapshot_dir);
  const auto dir = std::filesystem::path(config_.snapshot_dir);
  std::vector<std::vector<Eigen::Vector2d>> planned;
  {
    std::lock_guard lock(paths_mutex_);
    planned = planned_;
  }
  write_png((dir / ("top_down_" + when + ".png")).string(), sim_.top_down_image(planned));
  write_png((dir / ("head_camera_" + when + ".png")).string(), sim_.camera_image(/*noisy=*/false));
  log::info("sim: wrote {}/top_down_{}.png and head_camera_{}.png", config_.snapshot_dir, when, when);
}

void SimNode::run() {
  const bool lockstep = config_.mode == "lockstep";
  const double dt = config_.control_period;
  const auto& d = sim_.description();
  const long lidar_every = std::max(1L, std::lround(1.0 / (d.lidar.rate * dt)));
  const long camera_every = std::max(1L, std::lround(1.0 / (d.camera.rate * dt)));
  if (lockstep && config_.wait_for > 0) {
    log::info("sim: waiting for {} synchronous participant(s)", config_.wait_for);
    const auto t0 = Steady::now();
    while (synchronous_participants() < static_cast<std::size_t>(config_.wait_for) && !shutdown::requested()) {
      if (seconds_since(t0) > config_.wait_timeout) {
        log::warn("sim: only {} of {} participants after {} s: starting anyway", synchronous_participants(),
                  config_.wait_for, config_.wait_timeout);
        break;
      }
      // Participants join by acknowledging time 0.
      rosgraph_msgs::msg::Clock clock;
      clock.clock(dds::to_msg(Nanos{0}));
      clock_pub_->publish(clock);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  write_snapshots("start");
  const auto wall0 = Steady::now();
  double last_report = 0;
  while (!shutdown::requested() && !stopping()) {
    const long step = static_cast<long>(stats_.steps);
    publish_tick(step % lidar_every == 0, config_.camera && step % camera_every == 0);
    if (lockstep) {
      if (!wait_for_acks(sim_.time_ns())) break;
    } else {
      const auto due = wall0 + std::chrono::duration_cast<Steady::duration>(
                                   std::chrono::duration<double>(sim_.time() / config_.real_time_factor));
      std::this_thread::sleep_until(due);
    }
    const auto t0 = Steady::now();
    apply_commands();
    const auto t1 = Steady::now();
    stats_.commands_s += std::chrono::duration<double>(t1 - t0).count();
    sim_.step(dt);
    stats_.physics_s += seconds_since(t1);
    ++stats_.steps;
    if (sim_.time() - last_report >= 10.0) {
      last_report = sim_.time();
      log::info("sim: t = {:.1f} s, {:.1f}x real time, {} synchronous participant(s)", sim_.time(),
                sim_.time() / std::max(1e-9, seconds_since(wall0)), synchronous_participants());
    }
    if (config_.duration > 0 && sim_.time() >= config_.duration - 1e-9) break;
  }
  // The judge sees the world as the run ends, at the very last time.
  publish_tick(false, false, /*truth_due=*/true);
  // The last time must reach every reader before the participant goes.
  clock_pub_->wait_for_acknowledgments(std::chrono::seconds(1));
  truth_pub_->wait_for_acknowledgments(std::chrono::seconds(1));
  contacts_pub_->wait_for_acknowledgments(std::chrono::seconds(1));
  write_snapshots("end");
}

}  // namespace tiago::sim
