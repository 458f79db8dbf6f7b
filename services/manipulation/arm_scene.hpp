#pragma once
/// @file
/// The scene the arm knows, in the world frame, as a 2.5-D height map: a
/// grid over the floor whose cells hold the height of the top of whatever
/// stands there (solid from the floor up), or nothing. Built from what the
/// robot may know (DESIGN.md, "Honesty of the robot"): the surfaces of the
/// places file, the occupied cells of the lidar map that lie outside every
/// surface (obstacles of unknown height), and the objects perception
/// detected. Knows nothing of DDS.

#include "common/grid/grid.hpp"
#include "common/places/places.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace tiago::manipulation {

/// A detected object as a vertical column: a disc of `radius` round
/// `centre` (world, m; only x and y are used) from the floor up to `top`.
struct SceneObject {
  std::string name;                         ///< for messages: "jam_red", "cereal_blue"
  Eigen::Vector2d centre{0, 0};             ///< world, m
  double radius{0.05};                      ///< m
  double top{1.0};                          ///< world z of its top, m
};

struct SceneConfig {
  double resolution{0.025};        ///< m per cell (the map's)
  int occupied_threshold{65};      ///< map values at or above this are obstacles (0..100; -1 unknown is free)
  /// The lidar sees only its scan plane (z = 0.095 m): an occupied cell
  /// outside every surface is taken to be this high, m.
  double unknown_height{2.0};
  /// Gaps narrower than twice this between occupied map cells are filled
  /// (a morphological closing with a square of this half-width): a chair's
  /// legs become one block, for its seat and back are above the scan plane, m.
  double close_gaps{0.2};
  /// Each group of obstacles so linked (within twice close_gaps of one
  /// another, under a surface or not) that spans at most this in x and in
  /// y is filled to its convex hull off the surfaces, whichever way it is
  /// turned: a chair, also one pushed in under the table by a table leg, m.
  double fill_groups_up_to{0.8};
  /// The lidar's obstacles and the detected objects are grown by this in
  /// every direction when the arm is checked against them, m: they are
  /// known to a few centimetres (the map's cells, perception's sigma).
  double margin{0.03};
  /// The same for the places file's surfaces, m: known to the millimetre,
  /// and a horizontal grasp of a jar on a worktop holds the forearm 1.6 cm
  /// above it (the gripper's body 2.7 cm).
  double surface_margin{0.01};
  /// The same for what the camera saw (add_seen_heights), m: measured where
  /// it stands, to a cell; a box's faces seen beside its detected column
  /// stand 4 cm from the stock kitchen's purple jar, which the fingers clear.
  double seen_margin{0.01};
  double padding{0.5};             ///< m of grid round everything the scene holds
  /// The camera's height map (add_seen_heights): a cell seen lower than
  /// this is the floor, m.
  double seen_min_height{0.05};
  /// A seen height within this of what the cell already holds (a surface
  /// seen from above, a detected jar) adds nothing, m: the camera's noise.
  double seen_tolerance{0.03};
  /// ... nor within seen_tolerance of the highest top within this of the
  /// cell, m: a surface's edge seen from a pose that gps (1 cm) and the
  /// compass (5 mrad, 7.5 mm at 1.5 m) give is the surface, a few cm out
  /// (at level 2, "would touch something the camera saw" 7 cm in front of
  /// a worktop's edge refused grasps).
  double seen_edge{0.08};
  /// Seen cells this close to a point to clear (the jar being grasped, the
  /// place spot) are left out, m.
  double seen_clear_radius{0.08};
};

/// Where a cell's top comes from.
enum class SourceKind : std::uint8_t { kNone, kSurface, kMapObstacle, kObject, kSeen };

class ArmScene {
 public:
  /// An empty scene (nothing anywhere).
  ArmScene() = default;

  /// The scene from the places file, the lidar map (`map_info` and
  /// `map_cells` in nav_msgs/OccupancyGrid's layout; both may be empty) and
  /// the detected objects.
  /// @throws std::invalid_argument if map_cells does not match map_info, or
  /// a resolution, margin or height is not positive.
  ArmScene(const places::Places& places, const grid::GridInfo& map_info, const std::vector<std::int8_t>& map_cells,
           const std::vector<SceneObject>& objects, const SceneConfig& config = {});

  /// Adds what the head camera saw (perception's height_map: `cm` in
  /// nav_msgs/OccupancyGrid's layout over `info`, each cell the height seen
  /// in cm, -1 unseen) where it stands higher than the cell's top so far
  /// (and any within seen_edge: a surface's edge) by more than seen_tolerance
  /// and above seen_min_height: a chair's back, a
  /// box on the table. Cells within seen_clear_radius of a point of `clear`
  /// (world x, y) are left out.
  /// @throws std::invalid_argument if cm does not match info.
  void add_seen_heights(const grid::GridInfo& info, const std::vector<std::int8_t>& cm,
                        const std::vector<Eigen::Vector2d>& clear = {});

  static constexpr float kNothing = -std::numeric_limits<float>::infinity();

  const grid::GridInfo& info() const { return info_; }
  /// The top of a cell (world z, m), kNothing if there is nothing or the
  /// cell is outside the grid.
  float top(grid::Cell c) const { return info_.contains(c) ? tops_[static_cast<std::size_t>(info_.index(c))] : kNothing; }
  /// What the top of a cell is: a surface's name, "an obstacle of the map",
  /// an object's name; "" for nothing.
  std::string what(grid::Cell c) const;
  SourceKind kind(grid::Cell c) const;
  /// The margin of a cell of this kind, m.
  double margin(SourceKind kind) const {
    return kind == SourceKind::kSurface ? config_.surface_margin
           : kind == SourceKind::kSeen  ? config_.seen_margin
                                        : config_.margin;
  }
  /// The largest margin, m.
  double max_margin() const { return std::max({config_.margin, config_.surface_margin, config_.seen_margin}); }
  const SceneConfig& config() const { return config_; }
  bool empty() const { return tops_.empty(); }

  /// Cells per side of a block of the scene (below).
  static constexpr int kBlock = 4;
  /// An upper bound on top + margin over the block of kBlock x kBlock cells
  /// that holds cell (kBlock bx, kBlock by), kNothing outside the grid: a
  /// sphere whose lowest point is at or above it touches nothing in the
  /// block. The arm's check passes over such blocks, which for the arm
  /// above a table or a worktop are nearly all of them.
  float block_reach(int bx, int by) const {
    return bx >= 0 && by >= 0 && bx < blocks_x_ && by < blocks_y_
               ? block_reach_[static_cast<std::size_t>(by * blocks_x_ + bx)]
               : kNothing;
  }

 private:
  void raise(grid::Cell c, float top, SourceKind kind, std::uint16_t source);
  grid::GridInfo info_;
  SceneConfig config_;
  std::vector<float> tops_;
  int blocks_x_{0}, blocks_y_{0};
  std::vector<float> block_reach_;  ///< block_reach's, kept by raise()
  std::vector<SourceKind> kinds_;
  std::vector<std::uint16_t> sources_;  ///< index into names_ (surfaces, then objects)
  std::vector<std::string> names_;
};

}  // namespace tiago::manipulation
