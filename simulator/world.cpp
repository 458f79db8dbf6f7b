#include "simulator/world.hpp"

#include "common/config.hpp"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace tiago::sim {
namespace {

using config::GreaterThan;
using config::Numbers;

struct Vec2Config {
  std::vector<double> min{-5, -5}, max{5, 5};
  template <class V> void visit(V& v) {
    v("min", min, Numbers{2});
    v("max", max, Numbers{2});
  }
};

struct Pose2Config {
  double x{0}, y{0}, yaw{0};
  template <class V> void visit(V& v) {
    v("x", x);
    v("y", y);
    v("yaw", yaw, config::Range{-2 * M_PI, 2 * M_PI});
  }
};

struct FixtureConfig {
  std::string name;
  std::vector<double> size, position;
  double yaw{0};
  std::vector<double> colour{0.8, 0.8, 0.8};
  template <class V> void visit(V& v) {
    v("name", name);
    v("size", size, Numbers{3, 1e-4, 100});
    v("position", position, Numbers{3});
    v("yaw", yaw);
    v("colour", colour, Numbers{3, 0, 1});
  }
};

struct ChairPlace {
  std::string name;
  double x{0}, y{0}, yaw{0};
  template <class V> void visit(V& v) {
    v("name", name);
    v("x", x);
    v("y", y);
    v("yaw", yaw);
  }
};

struct ChairsConfig {
  bool enabled{true};
  std::vector<double> seat_size{0.42, 0.42, 0.04};
  double seat_height{0.45};
  double leg_size{0.04};
  double back_height{0.45};
  std::vector<double> colour{0.45, 0.3, 0.2};
  std::vector<ChairPlace> places;
  template <class V> void visit(V& v) {
    v("enabled", enabled);
    v("seat_size", seat_size, Numbers{3, 1e-3, 2});
    v("seat_height", seat_height, config::Range{0.05, 2});
    v("leg_size", leg_size, config::Range{0.005, 0.3});
    v("back_height", back_height, config::Range{0, 2});
    v("colour", colour, Numbers{3, 0, 1});
    v("places", places);
  }
};

struct JarConfig {
  std::string name, label;
  double radius{0.045}, grasp_radius{0.04}, height{0.115}, mass{0.5};
  std::vector<double> colour{0.5, 0.5, 0.5}, lid_colour{0.86, 0.88, 0.9}, position;
  double yaw{0};
  template <class V> void visit(V& v) {
    v("name", name);
    v("label", label);
    v("radius", radius, config::Range{0.005, 0.5});
    v("grasp_radius", grasp_radius, config::Range{0.005, 0.5});
    v("height", height, config::Range{0.01, 1});
    v("mass", mass, GreaterThan{0});
    v("colour", colour, Numbers{3, 0, 1});
    v("lid_colour", lid_colour, Numbers{3, 0, 1});
    v("position", position, Numbers{3});
    v("yaw", yaw);
  }
};

struct BoxConfig {
  std::string name;
  std::vector<double> size, colour{0.8, 0.6, 0.1}, position;
  double mass{1.0}, yaw{0};
  template <class V> void visit(V& v) {
    v("name", name);
    v("size", size, Numbers{3, 1e-3, 10});
    v("mass", mass, GreaterThan{0});
    v("colour", colour, Numbers{3, 0, 1});
    v("position", position, Numbers{3});
    v("yaw", yaw);
  }
};

struct WorldConfig {
  std::string name{"unnamed"};
  Vec2Config bounds;
  Pose2Config robot_start;
  std::vector<FixtureConfig> fixtures;
  ChairsConfig chairs;
  std::vector<JarConfig> jars;
  std::vector<BoxConfig> boxes;
  std::string placement_surface;
  template <class V> void visit(V& v) {
    v("name", name);
    v("bounds", bounds);
    v("robot_start", robot_start);
    v("fixtures", fixtures);
    v("chairs", chairs);
    v("jars", jars);
    v("boxes", boxes);
    v("placement_surface", placement_surface);
  }
};

Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }
Rgb rgb(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

Eigen::Isometry3d pose_of(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(p);
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return T;
}

/// A chair as boxes: seat, four legs, and a back on the chair's -x side
/// (a chair at yaw 0 faces +x).
void add_chair(const ChairsConfig& c, const ChairPlace& p, std::vector<Fixture>& out) {
  const Eigen::Isometry3d T = pose_of({p.x, p.y, 0}, p.yaw);
  const double sx = c.seat_size[0], sy = c.seat_size[1], st = c.seat_size[2];
  const Rgb colour = rgb(c.colour);
  auto add = [&](const std::string& part, Eigen::Vector3d size, Eigen::Vector3d centre) {
    out.push_back(Fixture{p.name + "_" + part, size, T * pose_of(centre, 0), colour});
  };
  add("seat", {sx, sy, st}, {0, 0, c.seat_height - st / 2});
  const double lx = sx / 2 - c.leg_size / 2, ly = sy / 2 - c.leg_size / 2, lh = c.seat_height - st;
  int i = 1;
  for (double dx : {-lx, lx})
    for (double dy : {-ly, ly})
      add("leg_" + std::to_string(i++), {c.leg_size, c.leg_size, lh}, {dx, dy, lh / 2});
  if (c.back_height > 0)
    add("back", {c.leg_size, sy, c.back_height}, {-sx / 2 + c.leg_size / 2, 0, c.seat_height + c.back_height / 2});
}

World build(const WorldConfig& c, const std::string& file) {
  World w;
  w.name = c.name;
  w.file = file;
  w.min = {c.bounds.min[0], c.bounds.min[1]};
  w.max = {c.bounds.max[0], c.bounds.max[1]};
  if (!(w.min.array() < w.max.array()).all())
    throw config::ConfigError(file, "bounds", "expected min < max in both x and y");
  w.robot_start = {c.robot_start.x, c.robot_start.y, c.robot_start.yaw};
  for (std::size_t i = 0; i < c.fixtures.size(); ++i) {
    const auto& f = c.fixtures[i];
    if (f.name.empty()) throw config::ConfigError(file, fmt::format("fixtures[{}].name", i), "every fixture needs a name");
    if (f.size.empty() || f.position.empty())
      throw config::ConfigError(file, fmt::format("fixtures[{}]", i), "expected `size` and `position`");
    w.fixtures.push_back(Fixture{f.name, vec3(f.size), pose_of(vec3(f.position), f.yaw), rgb(f.colour)});
  }
  if (c.chairs.enabled)
    for (const auto& p : c.chairs.places) add_chair(c.chairs, p, w.fixtures);
  for (std::size_t i = 0; i < c.jars.size(); ++i) {
    const auto& j = c.jars[i];
    const auto key = fmt::format("jars[{}]", i);
    if (j.name.empty() || j.position.empty())
      throw config::ConfigError(file, key, "expected at least `name` and `position`");
    if (j.grasp_radius > j.radius) throw config::ConfigError(file, key + ".grasp_radius", "expected <= radius");
    w.jars.push_back(Jar{j.name, j.label.empty() ? j.name : j.label, j.radius, j.grasp_radius, j.height, j.mass,
                         rgb(j.colour), rgb(j.lid_colour), vec3(j.position), j.yaw});
  }
  for (std::size_t i = 0; i < c.boxes.size(); ++i) {
    const auto& b = c.boxes[i];
    if (b.name.empty() || b.size.empty() || b.position.empty())
      throw config::ConfigError(file, fmt::format("boxes[{}]", i), "expected `name`, `size` and `position`");
    w.boxes.push_back(Box{b.name, vec3(b.size), b.mass, rgb(b.colour), vec3(b.position), b.yaw});
  }
  w.placement_surface = c.placement_surface;
  if (!w.placement_surface.empty()) {
    try {
      (void)w.fixture(w.placement_surface);
    } catch (const std::out_of_range&) {
      throw config::ConfigError(file, "placement_surface",
                                fmt::format("no fixture named '{}'", w.placement_surface));
    }
  }
  return w;
}

}  // namespace

const Fixture& World::fixture(const std::string& name) const {
  for (const auto& f : fixtures)
    if (f.name == name) return f;
  throw std::out_of_range("no fixture named " + name);
}

std::filesystem::path default_world_file() {
  if (const char* f = std::getenv("TIAGO_WORLD_FILE"); f && *f) return f;
  return std::filesystem::path(TIAGO_SOURCE_DIR) / "deploy/worlds/kitchen.yaml";
}

World load_world(const std::filesystem::path& file) {
  return build(config::load<WorldConfig>(file), file.string());
}

World parse_world(const std::string& yaml, const std::string& name) {
  return build(config::from_string<WorldConfig>(yaml, name), name);
}

}  // namespace tiago::sim
