#pragma once
/// @file
/// What a deployment may tell the robot in advance about its room: the
/// surfaces (worktops, the table the jars go to, other tables), each an
/// axis-aligned rectangle of the floor plan and the height of its top, as a
/// real deployment's semantic map names them (deploy/places/*.yaml). Never
/// objects, chairs, stand-points or place spots: those the robot finds.
/// Knows nothing of DDS.

#include <Eigen/Core>

#include <filesystem>
#include <string>
#include <vector>

namespace tiago::places {

/// One surface. Its top is the rectangle [min, max] of the floor plan at
/// `height`; underneath it is solid for all the robot knows (a cabinet, or
/// a table whose legs and chairs it must not reach into).
struct Surface {
  std::string name;
  std::string role{"other"};  ///< "worktop" (objects are fetched from it), "placement" (they go there), "other"
  std::vector<double> min, max;  ///< x, y of the top's corners, world, m
  double height{0};               ///< of the top above the floor, m

  Eigen::Vector2d lo() const { return {min[0], min[1]}; }
  Eigen::Vector2d hi() const { return {max[0], max[1]}; }
  Eigen::Vector2d centre() const { return (lo() + hi()) / 2; }
  /// Whether the floor-plan point lies on the top, `inset` m inside its edges.
  bool contains(const Eigen::Vector2d& p, double inset = 0) const;
  /// The floor-plan distance from `p` to the top's rectangle, m (0 inside).
  double distance(const Eigen::Vector2d& p) const;

  template <class V> void visit(V& v);
};

struct Places {
  std::vector<Surface> surfaces;

  /// The surfaces of a role, in the file's order.
  std::vector<const Surface*> with_role(const std::string& role) const;
  /// The one placement surface.
  const Surface& placement() const;
  /// The surface whose top holds the floor-plan point, or nullptr.
  const Surface* under(const Eigen::Vector2d& p) const;
  /// The surface an object stands on: the one under its centre whose top
  /// is within `tolerance` m of its base (centre z less `half_height`), or
  /// nullptr: a track the camera made of a jar while it was carried stays
  /// where it was seen, in mid-air.
  const Surface* standing_on(const Eigen::Vector3d& centre, double half_height, double tolerance = 0.07) const;

  template <class V> void visit(V& v) { v("surfaces", surfaces); }
};

/// deploy/places/kitchen.yaml of this source tree.
std::filesystem::path default_places_file();

/// @throws tiago::config::ConfigError naming the file and the key: a corner
/// that is not two finite numbers, a rectangle that is empty, a height not in
/// (0, 2.5] m, a repeated name, an unknown role, or not exactly one surface
/// whose role is "placement".
Places load_places(const std::filesystem::path& path = default_places_file());
/// The same from YAML text; `name` stands for the file in messages.
Places parse_places(const std::string& text, const std::string& name = "<string>");

}  // namespace tiago::places
