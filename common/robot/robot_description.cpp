#include "common/robot/robot_description.hpp"

#include "common/config.hpp"

#include <cstdlib>
#include <set>
#include <stdexcept>

#ifndef TIAGO_SOURCE_DIR
#define TIAGO_SOURCE_DIR "."
#endif

namespace tiago::robot {
namespace {

using config::ConfigError;
using config::Numbers;

struct ShapeConfig {
  std::string shape{"box"};
  std::vector<double> size;
  double radius{0}, length{0};
  std::vector<double> xyz{0, 0, 0}, rpy{0, 0, 0};
  template <class V> void visit(V& v) {
    v("shape", shape, config::OneOf{{"box", "cylinder", "sphere"}});
    v("size", size, Numbers{3, 1e-4, 10});
    v("radius", radius, config::Range{0, 5});
    v("length", length, config::Range{0, 10});
    v("xyz", xyz, Numbers{3});
    v("rpy", rpy, Numbers{3});
  }
};

struct JointConfig {
  std::string name, type{"fixed"}, parent, child;
  std::vector<double> xyz{0, 0, 0}, rpy{0, 0, 0};
  double lower{0}, upper{0}, velocity{0}, effort{0}, mass{0};
  std::vector<ShapeConfig> shapes;
  template <class V> void visit(V& v) {
    v("name", name);
    v("type", type, config::OneOf{{"fixed", "revolute", "prismatic"}});
    v("parent", parent);
    v("child", child);
    v("xyz", xyz, Numbers{3});
    v("rpy", rpy, Numbers{3});
    v("lower", lower);
    v("upper", upper);
    v("velocity", velocity, config::AtLeast{0});
    v("effort", effort, config::AtLeast{0});
    v("mass", mass, config::AtLeast{0});
    v("shapes", shapes);
  }
};

struct FrameConfig {
  std::string name, parent;
  std::vector<double> xyz{0, 0, 0}, rpy{0, 0, 0};
  template <class V> void visit(V& v) {
    v("name", name);
    v("parent", parent);
    v("xyz", xyz, Numbers{3});
    v("rpy", rpy, Numbers{3});
  }
};

struct BaseConfig : Base {
  template <class V> void visit(V& v) {
    v("wheel_radius", wheel_radius, config::GreaterThan{0});
    v("wheel_separation", wheel_separation, config::GreaterThan{0});
    v("wheel_width", wheel_width, config::GreaterThan{0});
    v("max_wheel_speed", max_wheel_speed, config::GreaterThan{0});
    v("max_wheel_acceleration", max_wheel_acceleration, config::GreaterThan{0});
    v("footprint_radius", footprint_radius, config::GreaterThan{0});
    v("height", height, config::GreaterThan{0});
    v("mass", mass, config::GreaterThan{0});
    v("wheel_mass", wheel_mass, config::GreaterThan{0});
    v("base_link_height", base_link_height, config::AtLeast{0});
  }
};

struct LidarConfig : Lidar {
  template <class V> void visit(V& v) {
    v("frame", frame);
    v("beams", beams, config::Range{1, 100000});
    v("field_of_view", field_of_view, config::Range{1e-3, 2 * M_PI});
    v("range_min", range_min, config::AtLeast{0});
    v("range_max", range_max, config::GreaterThan{0});
    v("rate", rate, config::GreaterThan{0});
    v("noise_sigma", noise_sigma, config::Range{0, 1});
    v("dropout", dropout, config::Range{0, 1});
  }
};

struct LocalisationConfig : Localisation {
  template <class V> void visit(V& v) {
    v("gps_sigma", gps_sigma, config::Range{0, 10});
    v("compass_sigma", compass_sigma, config::Range{0, 3.2});
    v("odometry_sigma", odometry_sigma, config::Range{0, 0.5});
  }
};

struct CameraConfig : Camera {
  template <class V> void visit(V& v) {
    v("frame", frame);
    v("width", width, config::Range{1, 4096});
    v("height", height, config::Range{1, 4096});
    v("horizontal_fov", horizontal_fov, config::Range{0.01, 3.1});
    v("depth_min", depth_min, config::AtLeast{0});
    v("depth_max", depth_max, config::GreaterThan{0});
    v("rate", rate, config::GreaterThan{0});
    v("depth_noise_base", depth_noise_base, config::Range{0, 1});
    v("depth_noise_quadratic", depth_noise_quadratic, config::Range{0, 1});
    v("depth_noise_offset", depth_noise_offset, config::Range{0, 10});
  }
};

struct GripperConfig : Gripper {
  template <class V> void visit(V& v) {
    v("finger_joints", finger_joints);
    v("grasp_force_threshold", grasp_force_threshold, config::GreaterThan{0});
  }
};

struct RobotConfig {
  std::string name{"robot"};
  BaseConfig base;
  std::vector<JointConfig> joints;
  std::vector<FrameConfig> frames;
  LidarConfig lidar;
  CameraConfig camera;
  LocalisationConfig localisation;
  GripperConfig gripper;
  std::map<std::string, std::map<std::string, double>> poses;
  std::string start_pose;
  template <class V> void visit(V& v) {
    v("name", name);
    v("base", base);
    v("joints", joints);
    v("frames", frames);
    v("lidar", lidar);
    v("camera", camera);
    v("localisation", localisation);
    v("gripper", gripper);
    v("poses", poses);
    v("start_pose", start_pose);
  }
};

void copy3(const std::vector<double>& from, double (&to)[3]) {
  for (int i = 0; i < 3; ++i) to[i] = from[i];
}

Shape to_shape(const ShapeConfig& c, const std::string& file, const std::string& key) {
  Shape s;
  copy3(c.xyz, s.xyz);
  copy3(c.rpy, s.rpy);
  if (c.shape == "box") {
    s.kind = Shape::Kind::kBox;
    if (c.size.empty()) throw ConfigError(file, key + ".size", "a box needs a size");
    copy3(c.size, s.size);
  } else if (c.shape == "cylinder") {
    s.kind = Shape::Kind::kCylinder;
    if (c.radius <= 0 || c.length <= 0) throw ConfigError(file, key, "a cylinder needs radius > 0 and length > 0");
    s.size[0] = s.size[1] = c.radius;
    s.size[2] = c.length;
  } else {
    s.kind = Shape::Kind::kSphere;
    if (c.radius <= 0) throw ConfigError(file, key + ".radius", "a sphere needs radius > 0");
    s.size[0] = s.size[1] = s.size[2] = c.radius;
  }
  return s;
}

RobotDescription build(const RobotConfig& c, const std::string& file) {
  RobotDescription d;
  d.name = c.name;
  d.file = file;
  d.base = c.base;
  std::set<std::string> links{"base_link"};
  std::set<std::string> joint_names;
  for (std::size_t i = 0; i < c.joints.size(); ++i) {
    const auto& j = c.joints[i];
    const auto key = fmt::format("joints[{}]", i);
    if (j.name.empty() || j.child.empty()) throw ConfigError(file, key, "a joint needs a name and a child link");
    if (!joint_names.insert(j.name).second) throw ConfigError(file, key + ".name", "duplicate joint '" + j.name + "'");
    if (!links.count(j.parent))
      throw ConfigError(file, key + ".parent",
                        fmt::format("unknown link '{}' (parents must come before their children)", j.parent));
    if (!links.insert(j.child).second) throw ConfigError(file, key + ".child", "link '" + j.child + "' has two parents");
    Joint out;
    out.name = j.name;
    out.type = j.type == "fixed" ? Joint::Type::kFixed : j.type == "revolute" ? Joint::Type::kRevolute
                                                                                 : Joint::Type::kPrismatic;
    out.parent = j.parent;
    out.child = j.child;
    copy3(j.xyz, out.xyz);
    copy3(j.rpy, out.rpy);
    out.lower = j.lower;
    out.upper = j.upper;
    out.velocity = j.velocity;
    out.effort = j.effort;
    out.mass = j.mass;
    if (out.type != Joint::Type::kFixed) {
      if (!(j.lower <= j.upper)) throw ConfigError(file, key, "expected lower <= upper");
      if (j.velocity <= 0 || j.effort <= 0)
        throw ConfigError(file, key, "a moving joint needs velocity > 0 and effort > 0");
    }
    for (std::size_t k = 0; k < j.shapes.size(); ++k)
      out.shapes.push_back(to_shape(j.shapes[k], file, fmt::format("{}.shapes[{}]", key, k)));
    d.joints.push_back(std::move(out));
  }
  std::set<std::string> frame_names;
  for (std::size_t i = 0; i < c.frames.size(); ++i) {
    const auto& f = c.frames[i];
    const auto key = fmt::format("frames[{}]", i);
    if (!links.count(f.parent)) throw ConfigError(file, key + ".parent", "unknown link '" + f.parent + "'");
    if (links.count(f.name) || !frame_names.insert(f.name).second)
      throw ConfigError(file, key + ".name", "name '" + f.name + "' is taken");
    Frame out;
    out.name = f.name;
    out.parent = f.parent;
    copy3(f.xyz, out.xyz);
    copy3(f.rpy, out.rpy);
    d.frames.push_back(out);
  }
  auto known_frame = [&](const std::string& n) { return links.count(n) || frame_names.count(n); };
  d.lidar = c.lidar;
  if (!known_frame(d.lidar.frame)) throw ConfigError(file, "lidar.frame", "unknown frame '" + d.lidar.frame + "'");
  if (d.lidar.range_min >= d.lidar.range_max) throw ConfigError(file, "lidar", "expected range_min < range_max");
  d.camera = c.camera;
  d.localisation = c.localisation;
  if (!known_frame(d.camera.frame)) throw ConfigError(file, "camera.frame", "unknown frame '" + d.camera.frame + "'");
  d.gripper = c.gripper;
  for (const auto& f : d.gripper.finger_joints)
    if (!joint_names.count(f)) throw ConfigError(file, "gripper.finger_joints", "unknown joint '" + f + "'");
  for (const auto& [pose, joints] : c.poses) {
    for (const auto& [name, value] : joints) {
      const auto key = fmt::format("poses.{}.{}", pose, name);
      const Joint* j = nullptr;
      for (const auto& candidate : d.joints)
        if (candidate.name == name) j = &candidate;
      if (!j || j->type == Joint::Type::kFixed) throw ConfigError(file, key, "not a moving joint of this robot");
      if (value < j->lower || value > j->upper)
        throw ConfigError(file, key, fmt::format("{} is outside the joint's range [{}, {}]", value, j->lower, j->upper));
    }
  }
  d.poses = c.poses;
  if (!c.start_pose.empty() && !d.poses.count(c.start_pose))
    throw ConfigError(file, "start_pose", fmt::format("no pose named '{}' under poses", c.start_pose));
  d.start_pose = c.start_pose;
  return d;
}

}  // namespace

const Joint& RobotDescription::joint(const std::string& name) const {
  for (const auto& j : joints)
    if (j.name == name) return j;
  throw std::out_of_range("no joint named " + name);
}

std::vector<std::string> RobotDescription::movable_joints() const {
  std::vector<std::string> names;
  for (const auto& j : joints)
    if (j.type != Joint::Type::kFixed) names.push_back(j.name);
  return names;
}

RobotDescription load_robot(const std::filesystem::path& file) {
  return build(config::load<RobotConfig>(file), file.string());
}

RobotDescription parse_robot(const std::string& yaml, const std::string& name) {
  return build(config::from_string<RobotConfig>(yaml, name), name);
}

std::filesystem::path default_robot_file() {
  if (const char* f = std::getenv("TIAGO_ROBOT_FILE"); f && *f) return f;
  return std::filesystem::path(TIAGO_SOURCE_DIR) / "deploy/robots/tiago.yaml";
}

}  // namespace tiago::robot
