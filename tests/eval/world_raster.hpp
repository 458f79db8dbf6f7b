#pragma once
/// @file
/// Evaluation only (it reads the world file, which is ground truth): the
/// world cut at one height and drawn on a grid, and how well a map built by
/// the robot agrees with it.

#include "common/grid/grid.hpp"
#include "simulator/world.hpp"

namespace tiago::eval {

/// 100 in every cell that a fixture's cross-section at height `z` (m)
/// overlaps, 0 elsewhere. Movable objects (jars, boxes) are left out.
grid::OccupancyGrid rasterise(const sim::World& world, const grid::GridInfo& info, double z);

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
/// iou = |surface ∩ map| / (|surface| + |map cells on free world cells|).
/// A map cell is occupied from `occupied_from`. The grids must have the
/// same GridInfo.
/// @throws std::invalid_argument if they do not, or `inside` is not on the floor.
MapAgreement compare(const grid::OccupancyGrid& map, const grid::OccupancyGrid& world, const Eigen::Vector2d& inside,
                     int occupied_from = 65);

}  // namespace tiago::eval
