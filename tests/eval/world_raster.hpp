#pragma once
/// @file
/// Evaluation only (it reads the world file, which is ground truth): the
/// world cut at one height and drawn on a grid, and how well a map built by
/// the robot agrees with it.

#include "common/grid/grid.hpp"
#include "services/mapping/cspace.hpp"
#include "simulator/world.hpp"

namespace tiago::eval {

/// Height of the lidar's scan plane above the floor, m: base_link at
/// 0.0985, the lidar 0.004 below it (deploy/robots/tiago.yaml).
inline constexpr double kLidarHeight = 0.0945;

/// 100 in every cell that a fixture's cross-section at height `z` (m)
/// overlaps, 0 elsewhere. Movable objects (jars, boxes) are left out.
grid::OccupancyGrid rasterise(const sim::World& world, const grid::GridInfo& info, double z);

/// The configuration space a perfect lidar map of `world` would give: the
/// world cut at the lidar's height on a grid over its bounds, inflated.
grid::OccupancyGrid perfect_cspace(const sim::World& world, double resolution = 0.025,
                                   const mapping::InflationConfig& inflation = {});

struct MapAgreement {
  double iou{0};                ///< see compare()
  std::size_t map_occupied{0};  ///< occupied cells in the map
  std::size_t world_visible{0}; ///< world surface cells the map could see
  std::size_t both{0};          ///< of those, the ones the map has occupied
  double coverage{0};           ///< fraction of the room's floor cells that the map knows
};

/// Compares the occupied cells of `map` with the world's visible surface:
/// the occupied world cells that share a side with a floor cell (a free
/// cell joined to `inside`, a point on the room's floor) which the map has
/// observed; the lidar cannot see inside a wall, or a face it never faced.
/// A surface cell is found if the map has an occupied cell within
/// `tolerance` cells of it; a map cell on the world's free floor is wrong
/// if no world obstacle is within `tolerance` cells (a face that lies on a
/// cell boundary is drawn on one side by the raster and hit on either by
/// the lidar). iou = found / (surface + wrong). A map cell is occupied
/// from `occupied_from`. The grids must have the same GridInfo.
/// @throws std::invalid_argument if they do not, or `inside` is not on the floor.
MapAgreement compare(const grid::OccupancyGrid& map, const grid::OccupancyGrid& world, const Eigen::Vector2d& inside,
                     int tolerance = 1, int occupied_from = 65);

/// A picture of the comparison, 1 cell `scale` pixels, north up: white
/// floor the map knows, grey unknown, green surface found, blue surface
/// missed, red wrong map cells, dark grey the rest of the world's
/// obstacles. Otherwise the arguments of compare().
void write_comparison_png(const std::string& path, const grid::OccupancyGrid& map, const grid::OccupancyGrid& world,
                          const Eigen::Vector2d& inside, int scale = 3, int tolerance = 1, int occupied_from = 65);

}  // namespace tiago::eval
