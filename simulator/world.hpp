#pragma once
/// @file
/// The world the simulator builds: fixed geometry (walls, counters, tables,
/// chairs, appliances) and the movable objects (jars, cereal boxes), read
/// from a world file (deploy/worlds/kitchen.yaml). A different kitchen is a
/// different file. This is ground truth: robot services never read it.

#include <Eigen/Geometry>

#include <filesystem>
#include <string>
#include <vector>

namespace tiago::sim {

struct Rgb {
  double r{0.8}, g{0.8}, b{0.8};  ///< 0..1
};

/// A box fixed in the world. `pose` maps box coordinates (centred) to world.
struct Fixture {
  std::string name;
  Eigen::Vector3d size;  ///< full extents, m
  Eigen::Isometry3d pose;
  Rgb colour;
};

struct Jar {
  std::string name;
  std::string label;       ///< colour label perception reports
  double radius;           ///< m
  double grasp_radius;     ///< m, where the fingers close
  double height;           ///< m
  double mass;             ///< kg
  Rgb colour;
  Rgb lid_colour;
  Eigen::Vector3d base;    ///< centre of the base, world, m
  double yaw;              ///< rad
};

struct Box {
  std::string name;
  Eigen::Vector3d size;    ///< full extents, m
  double mass;             ///< kg
  Rgb colour;
  Eigen::Vector3d base;    ///< centre of the bottom face, world, m
  double yaw;              ///< rad
};

struct Pose2 {
  double x{0}, y{0}, yaw{0};
};

/// The shape every chair of a world shares (the world file's `chairs:`): a
/// seat on four legs, and a back on the chair's -x side (a chair at yaw 0
/// faces +x).
struct ChairShape {
  Eigen::Vector3d seat_size{0.42, 0.42, 0.04};  ///< full extents, m
  double seat_height{0.45};                     ///< top of the seat above the floor, m
  double leg_size{0.04};                        ///< side of the square legs, m
  double back_height{0.45};                     ///< above the seat, m (0: no back)
  Rgb colour{0.45, 0.3, 0.2};
};

/// One chair of `chairs.places`, standing on the floor.
struct Chair {
  std::string name;
  Pose2 place;  ///< centre of the seat on the floor, and the chair's heading
};

/// A chair's boxes, named `<chair>_seat`, `<chair>_leg_1` .. `_leg_4` and
/// `<chair>_back` (World::fixtures holds them in this order).
std::vector<Fixture> chair_parts(const ChairShape& shape, const Chair& chair);

/// A chair pushed along a polyline during the run (the world file's
/// `motions:`): from simulated time `start_s` it slides along `path` at
/// `speed_mps`, keeping its yaw. `path.front()` is where the chair stands.
struct Motion {
  std::string object;  ///< the chair's name in `chairs.places`
  double start_s{0};   ///< simulated time when the push starts, s
  double speed_mps{0}; ///< along the path, m/s, in (0, 2]
  std::vector<Eigen::Vector2d> path;  ///< world x/y, m; at least two points
};

struct World {
  std::string name;
  std::string file;
  Eigen::Vector2d min, max;  ///< x/y rectangle holding the whole room
  Pose2 robot_start;
  std::vector<Fixture> fixtures;  ///< chairs already expanded into boxes
  std::vector<Jar> jars;
  std::vector<Box> boxes;
  std::string placement_surface;  ///< fixture on which jars count as placed
  /// Fixtures that are worktops, where jars may stand (`worktops:`), the
  /// east counter first in the stock kitchen.
  std::vector<std::string> worktops;
  ChairShape chair_shape;
  std::vector<Chair> chairs;      ///< empty when `chairs.enabled` is false
  std::vector<Motion> motions;    ///< chairs pushed during the run
  bool sensor_noise{false};       ///< the simulator turns its seeded sensor noise on

  /// @throws std::out_of_range if there is no fixture of that name.
  const Fixture& fixture(const std::string& name) const;
};

/// Reads and checks a world file. Besides the schema (unknown keys, types,
/// sizes, unknown surfaces or worktops) it rejects: a number that is not
/// finite; a jar or box that overlaps a fixture's volume (its bottom 2 mm
/// may sink into what it stands on), that overlaps another object, or whose
/// base is not within 1 cm of the floor (z = 0) or of the top of a fixture
/// under its centre; a motion of something that is not a chair, at a speed
/// outside (0, 2] m/s, with fewer than two points or not starting where the
/// chair stands. The robot start is checked by validate_robot_start(),
/// which needs the robot.
/// @throws tiago::config::ConfigError naming the file, the key and the
/// object of the first problem.
World load_world(const std::filesystem::path& file);

/// The kitchen shipped with the stack (deploy/worlds/kitchen.yaml of the
/// source tree, or $TIAGO_WORLD_FILE).
std::filesystem::path default_world_file();

/// Parses world YAML text; `name` stands for the file in messages.
/// @throws tiago::config::ConfigError as load_world().
World parse_world(const std::string& yaml, const std::string& name = "<string>");

/// Checks that a robot whose base is a circle of `footprint_radius` (m) and
/// whose body reaches `height` (m) above the floor is free at
/// `world.robot_start`: the circle overlaps no fixture (chairs included)
/// and no object whose bottom is below `height`. Touching is allowed.
/// @throws tiago::config::ConfigError naming world.file, `robot_start` and
/// what the robot is in.
/// @throws std::invalid_argument if the radius or the height is not positive.
void validate_robot_start(const World& world, double footprint_radius, double height);

/// An upright solid as the checks above see it: a circle (`kCylinder`,
/// radius `half.x()`) or a rectangle (`kBox`, half extents `half`, turned
/// by `yaw` about z) in x/y, extruded over [z_lo, z_hi]. Fixtures and
/// objects of a world only ever turn about z.
struct UprightSolid {
  enum class Kind { kCylinder, kBox };
  Kind kind{Kind::kBox};
  Eigen::Vector2d centre{0, 0};  ///< world x/y, m
  Eigen::Vector2d half{0, 0};    ///< m
  double yaw{0};                 ///< rad
  double z_lo{0}, z_hi{0};       ///< m
};
UprightSolid solid_of(const Fixture& fixture);
UprightSolid solid_of(const Jar& jar);
UprightSolid solid_of(const Box& box);

/// Horizontal distance (m) from `p` to the solid's footprint, 0 inside it.
double horizontal_distance(const UprightSolid& solid, const Eigen::Vector2d& p);

/// Whether two solids share volume: their z ranges overlap and their
/// footprints come closer than `gap` (m; 0: they intersect). Touching does
/// not count. Two boxes are compared along their four edge directions, so
/// for them `gap` is the clearance along one of those directions.
bool overlaps(const UprightSolid& a, const UprightSolid& b, double gap = 0);

}  // namespace tiago::sim
