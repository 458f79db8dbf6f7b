#include "simulator/world.hpp"

#include "common/config.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>

namespace tiago::sim {
namespace {

using config::GreaterThan;
using config::Numbers;

/// How far the bottom of a jar or box may sink into what it stands on, m.
constexpr double kBaseTolerance = 0.002;
/// How far above or below a surface a jar's or box's base may be and still
/// stand on it, m.
constexpr double kSupportTolerance = 0.01;
/// How far the first point of a motion may be from the chair, m.
constexpr double kMotionStartTolerance = 0.01;
/// Fastest push of a motion, m/s.
constexpr double kMaxMotionSpeed = 2.0;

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

struct MotionConfig {
  std::string object;
  double start{0}, speed{0};
  std::vector<std::vector<double>> path;
  template <class V> void visit(V& v) {
    v("object", object);
    v("start", start);
    v("speed", speed);
    v("path", path);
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
  std::vector<std::string> worktops;
  std::vector<MotionConfig> motions;
  bool sensor_noise{false};
  template <class V> void visit(V& v) {
    v("name", name);
    v("bounds", bounds);
    v("robot_start", robot_start);
    v("fixtures", fixtures);
    v("chairs", chairs);
    v("jars", jars);
    v("boxes", boxes);
    v("placement_surface", placement_surface);
    v("worktops", worktops);
    v("motions", motions);
    v("sensor_noise", sensor_noise);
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

double yaw_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

/// Corners of a box footprint, counter-clockwise.
std::array<Eigen::Vector2d, 4> corners(const UprightSolid& s) {
  const Eigen::Rotation2Dd R(s.yaw);
  return {s.centre + R * Eigen::Vector2d(s.half.x(), s.half.y()), s.centre + R * Eigen::Vector2d(-s.half.x(), s.half.y()),
          s.centre + R * Eigen::Vector2d(-s.half.x(), -s.half.y()),
          s.centre + R * Eigen::Vector2d(s.half.x(), -s.half.y())};
}

/// What an object standing in the world is, for the checks: its solid with
/// the bottom kBaseTolerance raised (it may sink that far into its support),
/// its base and its name.
struct Standing {
  UprightSolid solid;
  Eigen::Vector3d base;
  std::string key;   ///< `jars[0].position`
  std::string name;  ///< `jar 'honey_jar'`
};

void check_objects(const World& w) {
  std::vector<Standing> objects;
  for (std::size_t i = 0; i < w.jars.size(); ++i)
    objects.push_back({solid_of(w.jars[i]), w.jars[i].base, fmt::format("jars[{}].position", i),
                       fmt::format("jar '{}'", w.jars[i].name)});
  for (std::size_t i = 0; i < w.boxes.size(); ++i)
    objects.push_back({solid_of(w.boxes[i]), w.boxes[i].base, fmt::format("boxes[{}].position", i),
                       fmt::format("box '{}'", w.boxes[i].name)});
  std::vector<UprightSolid> fixtures;
  for (const auto& f : w.fixtures) fixtures.push_back(solid_of(f));
  for (auto& o : objects) {
    o.solid.z_lo += kBaseTolerance;
    for (std::size_t k = 0; k < fixtures.size(); ++k)
      if (overlaps(o.solid, fixtures[k]))
        throw config::ConfigError(w.file, o.key,
                                  fmt::format("{} at ({:.3f}, {:.3f}, {:.3f}) overlaps the volume of fixture '{}'",
                                              o.name, o.base.x(), o.base.y(), o.base.z(), w.fixtures[k].name));
    bool supported = std::abs(o.base.z()) <= kSupportTolerance;
    for (std::size_t k = 0; k < fixtures.size() && !supported; ++k)
      supported = std::abs(fixtures[k].z_hi - o.base.z()) <= kSupportTolerance &&
                  horizontal_distance(fixtures[k], o.base.head<2>()) == 0;
    if (!supported)
      throw config::ConfigError(
          w.file, o.key,
          fmt::format("{} stands on nothing: its base at ({:.3f}, {:.3f}, {:.3f}) is not within {} m of the floor "
                      "(z = 0) or of the top of a fixture under its centre",
                      o.name, o.base.x(), o.base.y(), o.base.z(), kSupportTolerance));
  }
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (std::size_t j = i + 1; j < objects.size(); ++j)
      if (overlaps(objects[i].solid, objects[j].solid))
        throw config::ConfigError(w.file, objects[j].key,
                                  fmt::format("{} overlaps {}", objects[j].name, objects[i].name));
}

std::vector<Motion> build_motions(const WorldConfig& c, const World& w, const std::string& file) {
  std::vector<Motion> out;
  for (std::size_t i = 0; i < c.motions.size(); ++i) {
    const auto& m = c.motions[i];
    const auto key = fmt::format("motions[{}]", i);
    const auto chair = std::find_if(w.chairs.begin(), w.chairs.end(), [&](const Chair& ch) { return ch.name == m.object; });
    if (chair == w.chairs.end())
      throw config::ConfigError(file, key + ".object",
                                fmt::format("no chair named '{}' (a motion pushes a chair of chairs.places)", m.object));
    const auto what = fmt::format("the motion of '{}'", m.object);
    if (m.start < 0) throw config::ConfigError(file, key + ".start", fmt::format("{}: expected a time of at least 0 s, got {}", what, m.start));
    if (!(m.speed > 0 && m.speed <= kMaxMotionSpeed))
      throw config::ConfigError(file, key + ".speed",
                                fmt::format("{}: expected a speed in (0, {}] m/s, got {}", what, kMaxMotionSpeed, m.speed));
    if (m.path.size() < 2)
      throw config::ConfigError(file, key + ".path",
                                fmt::format("{}: expected at least 2 points [x, y], got {}", what, m.path.size()));
    Motion motion{m.object, m.start, m.speed, {}};
    for (std::size_t k = 0; k < m.path.size(); ++k) {
      const auto pkey = fmt::format("{}.path[{}]", key, k);
      if (m.path[k].size() != 2)
        throw config::ConfigError(file, pkey, fmt::format("{}: expected a point [x, y], got {} numbers", what, m.path[k].size()));
      motion.path.emplace_back(m.path[k][0], m.path[k][1]);
    }
    const Eigen::Vector2d at(chair->place.x, chair->place.y);
    if ((motion.path.front() - at).norm() > kMotionStartTolerance)
      throw config::ConfigError(
          file, key + ".path[0]",
          fmt::format("{}: expected the path to start where the chair stands, ({}, {}), got ({}, {})", what, at.x(),
                      at.y(), motion.path.front().x(), motion.path.front().y()));
    out.push_back(std::move(motion));
  }
  return out;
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
    const auto key = fmt::format("fixtures[{}]", i);
    if (f.name.empty()) throw config::ConfigError(file, key + ".name", "every fixture needs a name");
    if (f.size.empty() || f.position.empty())
      throw config::ConfigError(file, key, fmt::format("fixture '{}': expected `size` and `position`", f.name));
    w.fixtures.push_back(Fixture{f.name, vec3(f.size), pose_of(vec3(f.position), f.yaw), rgb(f.colour)});
  }
  w.chair_shape = ChairShape{vec3(c.chairs.seat_size), c.chairs.seat_height, c.chairs.leg_size, c.chairs.back_height,
                             rgb(c.chairs.colour)};
  if (c.chairs.enabled)
    for (std::size_t i = 0; i < c.chairs.places.size(); ++i) {
      const auto& p = c.chairs.places[i];
      const auto key = fmt::format("chairs.places[{}]", i);
      if (p.name.empty()) throw config::ConfigError(file, key + ".name", "every chair needs a name");
      w.chairs.push_back(Chair{p.name, {p.x, p.y, p.yaw}});
      for (auto& part : chair_parts(w.chair_shape, w.chairs.back())) w.fixtures.push_back(std::move(part));
    }
  for (std::size_t i = 0; i < c.jars.size(); ++i) {
    const auto& j = c.jars[i];
    const auto key = fmt::format("jars[{}]", i);
    if (j.name.empty() || j.position.empty())
      throw config::ConfigError(file, key, "expected at least `name` and `position`");
    if (j.grasp_radius > j.radius) throw config::ConfigError(file, key + ".grasp_radius", "expected <= radius");
    const auto what = fmt::format("jar '{}'", j.name);
    w.jars.push_back(Jar{j.name, j.label.empty() ? j.name : j.label, j.radius, j.grasp_radius, j.height, j.mass,
                         rgb(j.colour), rgb(j.lid_colour), vec3(j.position), j.yaw});
  }
  for (std::size_t i = 0; i < c.boxes.size(); ++i) {
    const auto& b = c.boxes[i];
    const auto key = fmt::format("boxes[{}]", i);
    if (b.name.empty() || b.size.empty() || b.position.empty())
      throw config::ConfigError(file, key, "expected `name`, `size` and `position`");
    const auto what = fmt::format("box '{}'", b.name);
    w.boxes.push_back(Box{b.name, vec3(b.size), b.mass, rgb(b.colour), vec3(b.position), b.yaw});
  }
  w.placement_surface = c.placement_surface;
  auto require_fixture = [&](const std::string& key, const std::string& name) {
    try {
      (void)w.fixture(name);
    } catch (const std::out_of_range&) {
      throw config::ConfigError(file, key, fmt::format("no fixture named '{}'", name));
    }
  };
  if (!w.placement_surface.empty()) require_fixture("placement_surface", w.placement_surface);
  for (std::size_t i = 0; i < c.worktops.size(); ++i) require_fixture(fmt::format("worktops[{}]", i), c.worktops[i]);
  w.worktops = c.worktops;
  w.sensor_noise = c.sensor_noise;
  w.motions = build_motions(c, w, file);
  check_objects(w);
  return w;
}

}  // namespace

std::vector<Fixture> chair_parts(const ChairShape& c, const Chair& chair) {
  std::vector<Fixture> out;
  const Eigen::Isometry3d T = pose_of({chair.place.x, chair.place.y, 0}, chair.place.yaw);
  const double sx = c.seat_size.x(), sy = c.seat_size.y(), st = c.seat_size.z();
  auto add = [&](const std::string& part, Eigen::Vector3d size, Eigen::Vector3d centre) {
    out.push_back(Fixture{chair.name + "_" + part, size, T * pose_of(centre, 0), c.colour});
  };
  add("seat", {sx, sy, st}, {0, 0, c.seat_height - st / 2});
  const double lx = sx / 2 - c.leg_size / 2, ly = sy / 2 - c.leg_size / 2, lh = c.seat_height - st;
  int i = 1;
  for (double dx : {-lx, lx})
    for (double dy : {-ly, ly})
      add("leg_" + std::to_string(i++), {c.leg_size, c.leg_size, lh}, {dx, dy, lh / 2});
  if (c.back_height > 0)
    add("back", {c.leg_size, sy, c.back_height}, {-sx / 2 + c.leg_size / 2, 0, c.seat_height + c.back_height / 2});
  return out;
}

UprightSolid solid_of(const Fixture& f) {
  const Eigen::Vector3d p = f.pose.translation();
  return {UprightSolid::Kind::kBox, p.head<2>(), f.size.head<2>() / 2, yaw_of(f.pose), p.z() - f.size.z() / 2,
          p.z() + f.size.z() / 2};
}

UprightSolid solid_of(const Jar& j) {
  return {UprightSolid::Kind::kCylinder, j.base.head<2>(), {j.radius, j.radius}, j.yaw, j.base.z(),
          j.base.z() + j.height};
}

UprightSolid solid_of(const Box& b) {
  return {UprightSolid::Kind::kBox, b.base.head<2>(), b.size.head<2>() / 2, b.yaw, b.base.z(), b.base.z() + b.size.z()};
}

double horizontal_distance(const UprightSolid& s, const Eigen::Vector2d& p) {
  if (s.kind == UprightSolid::Kind::kCylinder) return std::max(0.0, (p - s.centre).norm() - s.half.x());
  const Eigen::Vector2d local = Eigen::Rotation2Dd(-s.yaw) * (p - s.centre);
  const Eigen::Vector2d outside = (local.cwiseAbs() - s.half).cwiseMax(0.0);
  return outside.norm();
}

bool overlaps(const UprightSolid& a, const UprightSolid& b, double gap) {
  // Shared faces, edges and the exact clearance `gap` do not count.
  constexpr double kEps = 1e-9;
  if (!(a.z_lo < b.z_hi - kEps && b.z_lo < a.z_hi - kEps)) return false;
  using Kind = UprightSolid::Kind;
  // Far apart: their bounding circles do not meet.
  auto bound = [](const UprightSolid& s) { return s.kind == Kind::kCylinder ? s.half.x() : s.half.norm(); };
  if ((a.centre - b.centre).norm() >= bound(a) + bound(b) + gap) return false;
  if (a.kind == Kind::kCylinder) return horizontal_distance(b, a.centre) < a.half.x() + gap - kEps;
  if (b.kind == Kind::kCylinder) return horizontal_distance(a, b.centre) < b.half.x() + gap - kEps;
  // Two rectangles: separating axes along the edges of each.
  const auto ca = corners(a), cb = corners(b);
  for (double yaw : {a.yaw, b.yaw})
    for (const Eigen::Vector2d& n : {Eigen::Vector2d(std::cos(yaw), std::sin(yaw)), Eigen::Vector2d(-std::sin(yaw), std::cos(yaw))}) {
      double alo = INFINITY, ahi = -INFINITY, blo = INFINITY, bhi = -INFINITY;
      for (const auto& v : ca) alo = std::min(alo, n.dot(v)), ahi = std::max(ahi, n.dot(v));
      for (const auto& v : cb) blo = std::min(blo, n.dot(v)), bhi = std::max(bhi, n.dot(v));
      if (blo - ahi >= gap - kEps || alo - bhi >= gap - kEps) return false;
    }
  return true;
}

void validate_robot_start(const World& w, double footprint_radius, double height) {
  if (!(footprint_radius > 0) || !(height > 0))
    throw std::invalid_argument("validate_robot_start: the footprint radius and the height must be positive");
  const Eigen::Vector2d at(w.robot_start.x, w.robot_start.y);
  auto reject = [&](const std::string& what) {
    throw config::ConfigError(w.file, "robot_start",
                              fmt::format("the robot's footprint (radius {} m) at ({}, {}) overlaps {}", footprint_radius,
                                          at.x(), at.y(), what));
  };
  // Touching is allowed: the robot may start against a wall.
  constexpr double kEps = 1e-9;
  for (const auto& f : w.fixtures) {
    const auto s = solid_of(f);
    if (s.z_lo < height && horizontal_distance(s, at) < footprint_radius - kEps) reject(fmt::format("fixture '{}'", f.name));
  }
  for (const auto& j : w.jars) {
    const auto s = solid_of(j);
    if (s.z_lo < height && horizontal_distance(s, at) < footprint_radius - kEps) reject(fmt::format("jar '{}'", j.name));
  }
  for (const auto& b : w.boxes) {
    const auto s = solid_of(b);
    if (s.z_lo < height && horizontal_distance(s, at) < footprint_radius - kEps) reject(fmt::format("box '{}'", b.name));
  }
}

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
