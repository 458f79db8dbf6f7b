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

struct World {
  std::string name;
  std::string file;
  Eigen::Vector2d min, max;  ///< x/y rectangle holding the whole room
  Pose2 robot_start;
  std::vector<Fixture> fixtures;  ///< chairs already expanded into boxes
  std::vector<Jar> jars;
  std::vector<Box> boxes;
  std::string placement_surface;  ///< fixture on which jars count as placed

  /// @throws std::out_of_range if there is no fixture of that name.
  const Fixture& fixture(const std::string& name) const;
};

/// Reads and checks a world file.
/// @throws tiago::config::ConfigError naming the file and the key of the
/// first problem (unknown key, wrong type, bad size, unknown surface...).
World load_world(const std::filesystem::path& file);

/// The kitchen shipped with the stack (deploy/worlds/kitchen.yaml of the
/// source tree, or $TIAGO_WORLD_FILE).
std::filesystem::path default_world_file();

/// Parses world YAML text; `name` stands for the file in messages.
World parse_world(const std::string& yaml, const std::string& name = "<string>");

}  // namespace tiago::sim
