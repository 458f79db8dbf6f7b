#include "simulator/simulation.hpp"

#include "common/logging.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace tiago::sim {
namespace {

/// The robot's body as two vertical cylinders for collisions with fixed
/// geometry: the base, and the torso column above it (offset back).
struct BodyCylinder {
  double x_offset, radius, z_lo, z_hi;
};

bool circle_hits_box(double cx, double cy, double r, const Fixture& f) {
  // Fixtures turn about z only: test in the box's own x/y.
  const Eigen::Vector3d local = f.pose.inverse() * Eigen::Vector3d(cx, cy, f.pose.translation().z());
  const double dx = std::max(std::abs(local.x()) - f.size.x() / 2, 0.0);
  const double dy = std::max(std::abs(local.y()) - f.size.y() / 2, 0.0);
  return dx * dx + dy * dy < r * r;
}

Eigen::Isometry3d shape_offset(const robot::Shape& s) {
  return robot::from_xyz_rpy(s.xyz, s.rpy);
}

/// Spheres inside a shape, along its longest axis no farther apart than
/// their radius (centres in the shape's frame).
std::vector<std::pair<Eigen::Vector3d, double>> spheres_inside(const robot::Shape& s) {
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  // full extents
  switch (s.kind) {
    case robot::Shape::Kind::kSphere: return {{Eigen::Vector3d::Zero(), s.size[0]}};
    case robot::Shape::Kind::kCylinder: extent = Eigen::Vector3d(2 * s.size[0], 2 * s.size[0], s.size[2]); break;
    case robot::Shape::Kind::kBox: extent = Eigen::Vector3d(s.size[0], s.size[1], s.size[2]); break;
  }
  int axis = 0;
  extent.maxCoeff(&axis);
  const double r = extent.minCoeff() / 2, run = extent[axis] - 2 * r;
  const int n = 1 + static_cast<int>(std::ceil(run / r));
  std::vector<std::pair<Eigen::Vector3d, double>> out;
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    c[axis] = n == 1 ? 0.0 : -run / 2 + run * i / (n - 1);
    out.emplace_back(c, r);
  }
  return out;
}

}  // namespace

Simulation::Simulation(World world, robot::RobotDescription description, SimulationOptions options)
    : world_(std::move(world)),
      kinematics_(description),
      options_(options),
      base_(description.base, world_.robot_start),
      servos_(kinematics_),
      loads_(kinematics_),
      overloaded_(kinematics_.joint_names().size(), false),
      physics_(std::make_unique<ObjectPhysics>(world_)),
      scene_(make_world_scene(world_)),
      rng_(options.seed) {
  // A start inside the furniture is a bad world file (exit 2), not a run
  // that begins in a collision; the body reaches 1.6 m, as base_collides()
  // models it.
  validate_robot_start(world_, kinematics_.description().base.footprint_radius, 1.6);
  if (options_.sensor_noise) {
    // A generator of its own, so that the other sensors' noise is the same
    // sequence whatever the odometry draws.
    std::mt19937 wheels(options_.seed ^ 0x0d0e7u);
    std::normal_distribution<double> error(0.0, description.localisation.odometry_sigma);
    for (double& scale : wheel_scale_) scale = 1 + error(wheels);
  }
  if (!description.start_pose.empty())
    servos_.set_positions(kinematics_.with_pose(description.start_pose, servos_.positions()));
  // The robot's links join the scene so that sensors see the robot itself.
  // The base body is left out of the lidar's scene: the scanner looks out
  // through a slot in it.
  const auto& d = kinematics_.description();
  {
    Primitive body{Primitive::Shape::kCylinder, Eigen::Isometry3d::Identity(),
                   Eigen::Vector3d(d.base.footprint_radius, d.base.footprint_radius, d.base.height / 2), 0};
    base_prim_ = scene_.scene.add(body);
    scene_.colours.push_back(Rgb{0.3, 0.3, 0.32});
  }
  for (const auto& j : d.joints) {
    const int link = kinematics_.link_index(j.child);
    for (const auto& s : j.shapes) {
      Primitive p;
      p.shape = s.kind == robot::Shape::Kind::kBox        ? Primitive::Shape::kBox
                : s.kind == robot::Shape::Kind::kCylinder ? Primitive::Shape::kCylinder
                                                          : Primitive::Shape::kSphere;
      p.half = s.kind == robot::Shape::Kind::kBox ? Eigen::Vector3d(s.size[0], s.size[1], s.size[2]) / 2
               : s.kind == robot::Shape::Kind::kCylinder ? Eigen::Vector3d(s.size[0], s.size[0], s.size[2] / 2)
                                                         : Eigen::Vector3d::Constant(s.size[0]);
      p.tag = scene_.scene.add(p);
      scene_.colours.push_back(Rgb{0.85, 0.85, 0.85});
      for (const auto& f : d.frames)
        if (f.name == d.camera.frame && f.parent == j.child) camera_prim_ = p.tag;
      robot_prims_.emplace_back(p.tag, link);
      robot_shape_offsets_.push_back(shape_offset(s));
    }
  }
  // The arm and the gripper body push the objects they run into; the
  // fingers touch a jar through the grasp alone.
  const int arm = kinematics_.link_index("arm_1_link");
  for (const auto& j : d.joints) {
    const bool finger = std::find(d.gripper.finger_joints.begin(), d.gripper.finger_joints.end(), j.name) !=
                        d.gripper.finger_joints.end();
    const int link = kinematics_.link_index(j.child);
    if (arm < 0 || !kinematics_.carries(arm, link) || finger) continue;
    for (const auto& shape : j.shapes)
      for (const auto& [c, r] : spheres_inside(shape)) push_spheres_.push_back({link, shape_offset(shape) * c, r});
  }
  // The gripper is the link the fingers hang from and all it carries.
  gripper_link_.assign(kinematics_.link_names().size(), false);
  if (!d.gripper.finger_joints.empty()) {
    const int hand = kinematics_.link_index(d.joint(d.gripper.finger_joints[0]).parent);
    for (std::size_t l = 0; l < gripper_link_.size(); ++l)
      gripper_link_[l] = hand >= 0 && (static_cast<int>(l) == hand || kinematics_.carries(hand, static_cast<int>(l)));
  }
  for (const auto& f : world_.fixtures)
    fixture_bodies_.push_back({f.name, Primitive{Primitive::Shape::kBox, f.pose, f.size / 2, 0}});
  for (std::size_t n = 0; n < world_.motions.size(); ++n) {
    const auto& m = world_.motions[n];
    MovingFixtures moving{n, {}, {}};
    for (std::size_t i = 0; i < world_.fixtures.size(); ++i)
      if (world_.fixtures[i].name.rfind(m.object + "_", 0) == 0) {
        moving.fixtures.push_back(i);
        moving.start.push_back(world_.fixtures[i].pose);
      }
    moving_.push_back(std::move(moving));
  }
  update_scene();
  if (!d.gripper.finger_joints.empty()) gripper_force_limit_ = d.joint(d.gripper.finger_joints[0]).effort;
}

std::optional<std::string> Simulation::command_gripper(double position, double max_force) {
  const auto& fingers = description().gripper.finger_joints;
  if (fingers.empty()) return "this robot has no gripper";
  if (!std::isfinite(max_force) || max_force < 0 || max_force > gripper_force_limit_)
    return fmt::format("gripper force {} outside [0, {}] N", max_force, gripper_force_limit_);
  // A parallel gripper's driver clamps the opening to its travel.
  const auto& j = description().joint(fingers[0]);
  if (!std::isfinite(position)) return fmt::format("gripper position {} is not finite", position);
  const double p = std::clamp(position, j.lower, j.upper);
  auto error = servos_.command(fingers, std::vector<double>(fingers.size(), p), {});
  if (!error) gripper_force_command_ = max_force;
  return error;
}

std::optional<std::string> Simulation::command_wheels(double left, double right) {
  auto error = base_.command(left, right);
  if (!error) wheels_moving_since_ = left == 0 && right == 0 ? std::nullopt : std::optional<Nanos>(time_);
  return error;
}

void Simulation::expire_wheel_command() {
  if (!wheels_moving_since_ || options_.command_timeout <= 0) return;
  const Nanos age = time_ - *wheels_moving_since_;
  if (age <= from_seconds(options_.command_timeout)) return;
  log::warn("sim: t = {:.2f} s: the last wheel command is {:.2f} s old, more than the {} s timeout: the base stops",
            time(), to_seconds(age), options_.command_timeout);
  base_.command(0, 0);
  wheels_moving_since_.reset();
}

void Simulation::step(double dt) {
  if (!(dt > 0)) throw std::invalid_argument("Simulation::step: dt must be positive");
  expire_wheel_command();
  const Pose2 before = base_.pose();
  base_.step(dt);
  if (const Fixture* f = base_collides(base_.pose())) {
    base_.set_pose(before);
    base_.halt();
    if (contacts_.touch({time(), "base", f->name, Eigen::Vector3d(before.x, before.y, 0)}))
      log::warn("sim: t = {:.2f} s: the base touches {} at ({:.3f}, {:.3f}, {:.3f})", time(), f->name, before.x,
                before.y, before.yaw);
  }
  count_wheels(before, base_.pose());
  step_joints(dt);
  update_gripper();
  push_objects();
  physics_->advance(dt);
  time_ += Nanos{std::llround(dt * 1e9)};
  play_motions(dt);
  detect_contacts();
  const Eigen::Vector2d at(base_.pose().x, base_.pose().y);
  if (trail_.empty() || (at - trail_.back()).norm() >= 0.05 || time_ - trail_time_ >= Nanos{500'000'000}) {
    trail_.push_back(at);
    trail_time_ = time_;
  }
}

const Fixture* Simulation::base_collides(const Pose2& p, const std::vector<std::size_t>* only) const {
  const auto& b = description().base;
  const BodyCylinder body[] = {{0.0, b.footprint_radius, 0.0, b.height}, {-0.062, 0.2, b.height, 1.6}};
  const std::size_t n = only ? only->size() : world_.fixtures.size();
  for (const auto& c : body) {
    const double cx = p.x + c.x_offset * std::cos(p.yaw), cy = p.y + c.x_offset * std::sin(p.yaw);
    for (std::size_t k = 0; k < n; ++k) {
      const Fixture& f = world_.fixtures[only ? (*only)[k] : k];
      const double z = f.pose.translation().z(), h = f.size.z() / 2;
      if (z + h < c.z_lo || z - h > c.z_hi) continue;
      if (circle_hits_box(cx, cy, c.radius, f)) return &f;
    }
  }
  return nullptr;
}

void Simulation::update_gripper() {
  const auto& fingers = description().gripper.finger_joints;
  if (fingers.size() != 2) return;
  const int il = kinematics_.joint_index(fingers[0]), ir = kinematics_.joint_index(fingers[1]);
  const Eigen::Isometry3d grasp = frame_in_world("grasp_frame");
  const Eigen::Vector3d closing = grasp.linear().col(1);  // fingers slide along the gripper's y
  const double threshold = description().gripper.grasp_force_threshold;

  // Which jar, if any, stands between the pads: its axis passes within its
  // grasp radius of the grasp point, across the closing direction, and the
  // grasp point is within its height.
  std::optional<std::size_t> between;
  double offset = 0;  // of the jar's axis from the grasp point, along `closing`
  for (std::size_t i = 0; i < world_.jars.size(); ++i) {
    const auto& jar = world_.jars[i];
    const Eigen::Isometry3d T = held_ == i ? grasp * held_in_grasp_ : physics_->pose(i);
    const Eigen::Vector3d axis = T.linear().col(2);
    const Eigen::Vector3d rel = grasp.translation() - T.translation();
    const double along = rel.dot(axis);
    const Eigen::Vector3d radial = rel - along * axis;
    if (along < 0.01 || along > jar.height - 0.01) continue;
    if (std::abs(axis.dot(closing)) > 0.3) continue;
    if (radial.norm() > jar.grasp_radius) continue;
    between = i;
    offset = -radial.dot(closing);
    break;
  }
  between_ = between;
  // A position-controlled finger with a force limit stalls on the object
  // and presses with that limit.
  Eigen::VectorXd q = servos_.positions();
  force_left_ = force_right_ = 0;
  if (between) {
    const double r = world_.jars[*between].grasp_radius;
    const double stop_left = r + offset, stop_right = r - offset;
    const bool left_stalled = q[il] <= stop_left && servos_.targets()[il] < stop_left;
    const bool right_stalled = q[ir] <= stop_right && servos_.targets()[ir] < stop_right;
    if (left_stalled) {
      q[il] = stop_left;
      force_left_ = gripper_force_command_;
    }
    if (right_stalled) {
      q[ir] = stop_right;
      force_right_ = gripper_force_command_;
    }
    servos_.hold(il, q[il]);
    servos_.hold(ir, q[ir]);
  }
  // The attachment: granted only while both fingers press hard enough.
  const bool pressing = between && force_left_ >= threshold && force_right_ >= threshold;
  if (pressing && !held_) {
    held_ = between;
    held_in_grasp_ = grasp.inverse() * physics_->pose(*held_);
  } else if (!pressing && held_) {
    // Let go: from here on the physics has it, and it falls if unsupported.
    physics_->place(*held_, grasp * held_in_grasp_);
    held_.reset();
  }
  if (held_) physics_->place(*held_, grasp * held_in_grasp_, /*wake=*/false);
}

Eigen::Isometry3d Simulation::base_footprint() const {
  const auto& p = base_.pose();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(p.x, p.y, 0));
  T.rotate(Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()));
  return T;
}

Eigen::Isometry3d Simulation::base_link_in_world() const {
  Eigen::Isometry3d base_link = base_footprint();
  base_link.translate(Eigen::Vector3d(0, 0, description().base.base_link_height));
  return base_link;
}

Eigen::Isometry3d Simulation::frame_in_world(const std::string& name) const {
  return base_link_in_world() * kinematics_.pose(name, servos_.positions());
}

void Simulation::step_joints(double dt) {
  // A held jar weighs on the arm at its centre of mass.
  Payload payload;
  if (held_) {
    const auto& jar = world_.jars[*held_];
    payload.mass = jar.mass;
    payload.link = kinematics_.link_index(description().joint(description().gripper.finger_joints.at(0)).parent);
    payload.at = base_link_in_world().inverse() * physics_->pose(*held_) * Eigen::Vector3d(0, 0, jar.height / 2);
  }
  const JointLoads loads = loads_.loads(servos_.positions(), payload);
  servos_.step(dt, loads);
  std::vector<bool> now(overloaded_.size(), false);
  for (int i : servos_.overloaded()) {
    now[static_cast<std::size_t>(i)] = true;
    if (!overloaded_[static_cast<std::size_t>(i)])
      log::warn("sim: t = {:.2f} s: {} needs {:.1f} to hold its load, more than its effort limit {:.1f}: it sinks", time(),
                kinematics_.joint_names()[static_cast<std::size_t>(i)], std::abs(loads.gravity[i]),
                description().joint(kinematics_.joint_names()[static_cast<std::size_t>(i)]).effort);
  }
  overloaded_ = std::move(now);
}

void Simulation::push_objects() {
  const auto links = kinematics_.link_poses(servos_.positions());
  const Eigen::Isometry3d base_link = base_link_in_world();
  std::vector<Pusher> pushers;
  pushers.reserve(push_spheres_.size());
  for (const auto& s : push_spheres_)
    pushers.push_back({base_link * links[static_cast<std::size_t>(s.link)] * s.centre, s.radius});
  physics_->set_pushers(pushers, held_ ? static_cast<int>(*held_) : -1);
}

void Simulation::play_motions(double dt) {
  for (auto& m : moving_) {
    const auto& motion = world_.motions[m.motion];
    const auto& path = motion.path;
    if (time() <= motion.start_s) continue;
    // The part of this step after the push starts.
    const double step = std::min(dt, time() - motion.start_s) * motion.speed_mps;
    double s = m.travelled + step;
    Eigen::Vector2d at = path.back();
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      const double leg = (path[k + 1] - path[k]).norm();
      if (s <= leg) {
        at = path[k] + (leg > 0 ? s / leg : 0.0) * (path[k + 1] - path[k]);
        break;
      }
      s -= leg;
    }
    const Eigen::Vector2d shift = at - path.front();
    std::vector<Eigen::Isometry3d> before;
    for (const std::size_t i : m.fixtures) before.push_back(world_.fixtures[i].pose);
    auto place = [&](const std::vector<Eigen::Isometry3d>& poses) {
      for (std::size_t k = 0; k < m.fixtures.size(); ++k) world_.fixtures[m.fixtures[k]].pose = poses[k];
    };
    std::vector<Eigen::Isometry3d> next;
    for (const auto& T0 : m.start) {
      Eigen::Isometry3d T = T0;
      T.pretranslate(Eigen::Vector3d(shift.x(), shift.y(), 0));
      next.push_back(T);
    }
    place(next);
    if (const Fixture* f = base_collides(base_.pose(), &m.fixtures)) {
      // The robot is in the way: the chair stays touching it.
      place(before);
      const Pose2 p = base_.pose();
      if (contacts_.touch({time(), "base", f->name, Eigen::Vector3d(p.x, p.y, 0)}))
        log::warn("sim: t = {:.2f} s: {} is pushed against the robot at ({:.3f}, {:.3f}, {:.3f}) ({} touches it) "
                  "and waits",
                  time(), motion.object, p.x, p.y, p.yaw, f->name);
      m.held = true;
      continue;
    }
    if (m.held) log::info("sim: t = {:.2f} s: the push of {} goes on", time(), motion.object);
    m.held = false;
    m.travelled += step;
    for (std::size_t k = 0; k < m.fixtures.size(); ++k) {
      const std::size_t i = m.fixtures[k];
      fixture_bodies_[i].shape.pose = next[k];
      scene_.scene.set_pose(scene_.first_fixture + static_cast<int>(i), next[k]);
    }
  }
}

void Simulation::detect_contacts() {
  // How deep two shapes must meet to count: resting face to face is not a
  // contact, and the physics lets objects sink a fraction of a millimetre.
  constexpr double kMargin = 0.002;
  // A carried jar may rest on a surface at its base (picked up, set down):
  // its lowest centimetre is left out of its shape.
  constexpr double kCarriedBase = 0.01;
  const auto& d = description();
  const Eigen::Isometry3d base_link = base_link_in_world();
  const auto links = kinematics_.link_poses(servos_.positions());
  const auto& prims = scene_.scene.primitives();

  std::vector<ContactLog::Body> robot;
  std::vector<int> robot_link;  // per robot body: its link, or -1 (the base, a carried jar)
  {
    Eigen::Isometry3d body = base_footprint();
    body.translate(Eigen::Vector3d(0, 0, d.base.height / 2));
    robot.push_back({"base", Primitive{Primitive::Shape::kCylinder, body,
                                       Eigen::Vector3d(d.base.footprint_radius, d.base.footprint_radius,
                                                       d.base.height / 2),
                                       0}});
    robot_link.push_back(-1);
  }
  for (std::size_t i = 0; i < robot_prims_.size(); ++i) {
    const auto [prim, link] = robot_prims_[i];
    Primitive p = prims[static_cast<std::size_t>(prim)];
    p.pose = base_link * links[static_cast<std::size_t>(link)] * robot_shape_offsets_[i];
    robot.push_back({kinematics_.link_names()[static_cast<std::size_t>(link)], p});
    robot_link.push_back(link);
  }
  if (held_) {
    const auto& jar = world_.jars[*held_];
    Eigen::Isometry3d T = physics_->pose(*held_);
    T.translate(Eigen::Vector3d(0, 0, (jar.height + kCarriedBase) / 2));
    robot.push_back({"carried " + jar.name,
                     Primitive{Primitive::Shape::kCylinder, T,
                               Eigen::Vector3d(jar.radius, jar.radius, (jar.height - kCarriedBase) / 2), 0}});
    robot_link.push_back(-1);
  }

  std::vector<ContactLog::Body> world = fixture_bodies_;
  const std::size_t first_object = world.size();
  for (std::size_t i = 0; i < world_.jars.size(); ++i) {
    const auto& jar = world_.jars[i];
    Eigen::Isometry3d T = physics_->pose(i);
    T.translate(Eigen::Vector3d(0, 0, jar.height / 2));
    world.push_back(
        {jar.name, Primitive{Primitive::Shape::kCylinder, T, Eigen::Vector3d(jar.radius, jar.radius, jar.height / 2), 0}});
  }
  for (std::size_t i = 0; i < world_.boxes.size(); ++i) {
    const auto& box = world_.boxes[i];
    Eigen::Isometry3d T = physics_->pose(world_.jars.size() + i);
    T.translate(Eigen::Vector3d(0, 0, box.size.z() / 2));
    world.push_back({box.name, Primitive{Primitive::Shape::kBox, T, box.size / 2, 0}});
  }

  // The gripper may touch the jar it grasps or holds; a carried jar is not
  // in contact with itself.
  const std::optional<std::size_t> grasped = held_ ? held_ : between_;
  const auto is_gripper = [&](std::size_t r) {
    return robot_link[r] >= 0 && gripper_link_[static_cast<std::size_t>(robot_link[r])];
  };
  const std::size_t jars_end = first_object + world_.jars.size();
  auto allowed = [&](std::size_t r, std::size_t w) {
    if (w < first_object) return false;
    const std::size_t object = w - first_object;
    if (held_ && r == robot.size() - 1 && object == *held_) return true;
    // The gripper meets a jar in its grasp zone, checked below.
    return is_gripper(r) && w < jars_end;
  };
  // The base is stopped before it meets a fixture, and that contact is
  // recorded in step(); here it meets objects (a box on the floor) and
  // whatever moves into it.
  auto report = [](const std::vector<ContactEvent>& started) {
    for (const auto& e : started)
      log::warn("sim: t = {:.2f} s: {} touches {} at ({:.3f}, {:.3f}, {:.3f})", e.time_s, e.robot_part, e.other,
                e.where.x(), e.where.y(), e.where.z());
  };
  report(contacts_.update(time(), robot, world, allowed, kMargin));
  // The gripper opens to a jar's full diameter: the world file gives each
  // jar a slimmer grasp zone where the fingers close (grasp_radius, the
  // modelling choice facts/kitchen.md allows), and the gripper's links are
  // checked against the jar as that zone.
  std::vector<ContactLog::Body> gripper, grip_zones;
  for (std::size_t r = 0; r < robot.size(); ++r)
    if (is_gripper(r)) gripper.push_back(robot[r]);
  for (std::size_t i = 0; i < world_.jars.size(); ++i) {
    auto zone = world[first_object + i];
    zone.shape.half.x() = zone.shape.half.y() = world_.jars[i].grasp_radius;
    grip_zones.push_back(zone);
  }
  report(contacts_.update(time(), gripper, grip_zones,
                          [&](std::size_t, std::size_t j) { return grasped && j == *grasped; }, kMargin));
}

Eigen::VectorXd Simulation::joint_efforts() const {
  Eigen::VectorXd e = servos_.efforts();
  // A finger pressing on a jar pushes with the gripper's force.
  const auto& fingers = description().gripper.finger_joints;
  if (fingers.size() == 2) {
    if (force_left_ > 0) e[kinematics_.joint_index(fingers[0])] = force_left_;
    if (force_right_ > 0) e[kinematics_.joint_index(fingers[1])] = force_right_;
  }
  return e;
}

void Simulation::update_scene() {
  // The jars where the physics has them (a cylinder's centre is half its
  // height above its base).
  for (std::size_t i = 0; i < world_.jars.size(); ++i) {
    Eigen::Isometry3d T = physics_->pose(i);
    T.translate(Eigen::Vector3d(0, 0, world_.jars[i].height / 2));
    scene_.scene.set_pose(scene_.first_jar + static_cast<int>(i), T);
  }
  for (std::size_t i = 0; i < world_.boxes.size(); ++i) {
    Eigen::Isometry3d T = physics_->pose(world_.jars.size() + i);
    T.translate(Eigen::Vector3d(0, 0, world_.boxes[i].size.z() / 2));
    scene_.scene.set_pose(scene_.first_box + static_cast<int>(i), T);
  }
  Eigen::Isometry3d base_link = base_footprint();
  base_link.translate(Eigen::Vector3d(0, 0, description().base.base_link_height));
  const auto links = kinematics_.link_poses(servos_.positions());
  Eigen::Isometry3d body = base_footprint();
  body.translate(Eigen::Vector3d(0, 0, description().base.height / 2));
  scene_.scene.set_pose(base_prim_, body);
  for (std::size_t i = 0; i < robot_prims_.size(); ++i) {
    const auto [prim, link] = robot_prims_[i];
    scene_.scene.set_pose(prim, base_link * links[static_cast<std::size_t>(link)] * robot_shape_offsets_[i]);
  }
  scene_.scene.build();
}

void Simulation::count_wheels(const Pose2& from, const Pose2& to) {
  // What each wheel rolled to take the base from `from` to `to`, as the
  // encoders count it, integrated from the odometry's last pose.
  const double c = std::cos(from.yaw), s = std::sin(from.yaw);
  const double fwd = c * (to.x - from.x) + s * (to.y - from.y);
  const double turn = std::remainder(to.yaw - from.yaw, 2 * std::numbers::pi);
  const double half = description().base.wheel_separation / 2;
  const double left = (fwd - turn * half) * wheel_scale_[0], right = (fwd + turn * half) * wheel_scale_[1];
  const double along = (left + right) / 2, rotation = (right - left) / (2 * half);
  const double mid = odometry_.yaw + rotation / 2;
  odometry_.x += along * std::cos(mid);
  odometry_.y += along * std::sin(mid);
  odometry_.yaw = std::remainder(odometry_.yaw + rotation, 2 * std::numbers::pi);
}

Pose2 Simulation::measured_pose() {
  Pose2 p = base_.pose();
  if (!options_.sensor_noise) return p;
  const auto& n = description().localisation;
  std::normal_distribution<double> unit(0.0, 1.0);
  p.x += n.gps_sigma * unit(rng_);
  p.y += n.gps_sigma * unit(rng_);
  p.yaw = std::remainder(p.yaw + n.compass_sigma * unit(rng_), 2 * std::numbers::pi);
  return p;
}

std::vector<float> Simulation::lidar_scan() {
  update_scene();
  auto spec = description().lidar;
  if (!options_.sensor_noise) spec.noise_sigma = spec.dropout = 0;
  if (options_.lidar_noise_sigma > 0) spec.noise_sigma = options_.lidar_noise_sigma;
  return scan_lidar(scene_.scene, spec, frame_in_world(spec.frame), rng_, base_prim_);
}

RgbdImage Simulation::camera_image(bool noisy) {
  update_scene();
  const auto& spec = description().camera;
  auto img = render_rgbd(scene_, spec, frame_in_world(spec.frame), camera_prim_);
  if (noisy && options_.sensor_noise) {
    std::normal_distribution<float> unit(0.0f, 1.0f);
    for (auto& z : img.depth) {
      if (!std::isfinite(z) || z <= 0) continue;
      const double off = z - spec.depth_noise_offset;
      z += static_cast<float>(spec.depth_noise_base + spec.depth_noise_quadratic * off * off) * unit(rng_);
    }
  }
  return img;
}

RgbdImage Simulation::top_down_image(const std::vector<std::vector<Eigen::Vector2d>>& planned) {
  update_scene();
  constexpr double kMetresPerPixel = 0.01;
  auto img = render_top_down(scene_, world_.min, world_.max, kMetresPerPixel);
  // A dot of (2 half + 1) px at world (x, y).
  auto dot = [&](const Eigen::Vector2d& p, int half, std::array<std::uint8_t, 3> colour) {
    const int u = static_cast<int>((p.x() - world_.min.x()) / kMetresPerPixel);
    const int v = static_cast<int>((world_.max.y() - p.y()) / kMetresPerPixel);
    for (int dv = -half; dv <= half; ++dv)
      for (int du = -half; du <= half; ++du) {
        if (u + du < 0 || u + du >= img.width || v + dv < 0 || v + dv >= img.height) continue;
        const auto i = static_cast<std::size_t>(3 * ((v + dv) * img.width + u + du));
        std::copy(colour.begin(), colour.end(), img.rgb.begin() + static_cast<std::ptrdiff_t>(i));
      }
  };
  auto polyline = [&](const std::vector<Eigen::Vector2d>& points, int half, std::array<std::uint8_t, 3> colour) {
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
      const int steps = 1 + static_cast<int>((points[k + 1] - points[k]).norm() / (0.5 * kMetresPerPixel));
      for (int s = 0; s <= steps; ++s) dot(points[k] + (points[k + 1] - points[k]) * s / steps, half, colour);
    }
    if (points.size() == 1) dot(points[0], half, colour);
  };
  polyline(trail_, 1, {30, 170, 60});
  for (const auto& path : planned) polyline(path, 0, {40, 90, 220});
  for (const auto& jar : world_.jars) {
    const Eigen::Vector2d centre = jar.base.head<2>();
    for (int a = 0; a < 72; ++a) {
      const double t = a * 2 * std::numbers::pi / 72;
      dot(centre + (jar.radius + 0.02) * Eigen::Vector2d(std::cos(t), std::sin(t)), 0, {240, 140, 0});
    }
  }
  return img;
}

std::vector<ObjectState> Simulation::objects() const {
  std::vector<ObjectState> out;
  for (std::size_t i = 0; i < physics_->names().size(); ++i) out.push_back({physics_->names()[i], physics_->pose(i)});
  return out;
}

}  // namespace tiago::sim
