#pragma once
/// @file
/// The configuration space of a round robot on an occupancy grid: a cell is
/// forbidden (100) when the robot's centre there would bring its footprint
/// within `margin` of an obstacle; beyond that a cost falls off
/// exponentially with the distance, like Nav2's inflation layer, so that a
/// planner that adds cost keeps away from walls. Knows nothing of DDS.

#include "common/grid/grid.hpp"

namespace tiago::mapping {

struct InflationConfig {
  double robot_radius{0.265};    ///< m, the footprint (facts/tiago.md)
  double margin{0.05};           ///< m of clearance added to the radius
  double cost_radius{0.6};       ///< m from an obstacle beyond which the cost is 0
  double cost_scaling{6.0};      ///< 1/m: cost = 99 * exp(-scaling * (d - radius - margin))
  int occupied_from{65};         ///< map values from which a cell is an obstacle
  bool unknown_is_obstacle{true};  ///< unknown cells block (never plan through the unseen)
};

/// The configuration space of `map`: 100 where the robot's centre may not
/// be, 1..99 near an obstacle, 0 free. Unknown cells are obstacles when
/// `unknown_is_obstacle`, else they stay -1 and block nothing. An obstacle
/// cell is taken to fill its square: the clearance of a cell is the
/// distance between the centres less half a cell.
grid::OccupancyGrid inflate(const grid::OccupancyGrid& map, const InflationConfig& config);

/// A floor-plan rectangle (world, m) that is solid for all the robot
/// knows: a surface of the places file, whose top the lidar's plane passes
/// under (a worktop's overhang, a table's top between its legs).
struct Solid {
  Eigen::Vector2d lo, hi;
};

/// `map` with every cell whose centre lies in one of `solids` occupied (100).
/// The map stays the lidar's; this is for the configuration space.
grid::OccupancyGrid with_solids(grid::OccupancyGrid map, const std::vector<Solid>& solids);

/// Euclidean distance (m) from each cell's centre to the nearest obstacle
/// cell's centre (0 on obstacles); obstacles per `inflate`'s rules. Cells
/// with no obstacle anywhere get a large value.
grid::Grid<float> obstacle_distance(const grid::OccupancyGrid& map, const InflationConfig& config);

}  // namespace tiago::mapping
