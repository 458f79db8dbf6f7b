#pragma once
/// @file
/// The configuration space of a round robot on an occupancy grid: a cell is
/// forbidden (100) when the robot's centre there would bring its footprint
/// within `pass_margin` of an obstacle; within `margin` it is
/// grid::kPassOnly (the robot fits through a narrow gap there, with less
/// room than it wants to stop or turn in); beyond that a cost falls off
/// exponentially with the distance, like Nav2's inflation layer, so that a
/// planner that adds cost keeps away from walls. Knows nothing of DDS.

#include "common/config.hpp"
#include "common/grid/grid.hpp"

#include <cstdint>
#include <vector>

namespace tiago::mapping {

struct InflationConfig {
  double robot_radius{0.265};    ///< m, the footprint (facts/tiago.md)
  double margin{0.05};           ///< m of clearance added to the radius
  /// m: from the radius plus this up to the radius plus `margin`, cells are
  /// grid::kPassOnly. Equal to `margin`: no such band.
  double pass_margin{0.05};
  double cost_radius{0.6};       ///< m from an obstacle beyond which the cost is 0
  double cost_scaling{6.0};      ///< 1/m: cost = 99 * exp(-scaling * (d - radius - margin))
  int occupied_from{65};         ///< map values from which a cell is an obstacle
  bool unknown_is_obstacle{true};  ///< unknown cells block (never plan through the unseen)
};

/// The configuration space of `map`: 100 where the robot's centre may not
/// be, grid::kPassOnly where it only passes, 1..grid::kHighestCost near an
/// obstacle, 0 free. Unknown cells are obstacles when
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

/// What the head camera saw standing on the floor that the lidar's plane
/// (9.45 cm) misses: a chair's seat, a low box, a table the places file
/// does not know. perception's `height_map` gives each cell's highest
/// surface below its ceiling; the height map lowers a cell again where a
/// frame looks through its old top (a chair moved away), which is the
/// clearing by ray tracing that a voxel layer does.
struct SeenLayerConfig {
  bool enabled{true};
  /// m above the floor: lower is floor (the depth's noise, a rug).
  double floor_margin{0.05};
  /// m: a seen cell this near a solid is that solid, seen from a pose that
  /// gps and the compass know to a centimetre or two (a worktop's edge
  /// would otherwise grow by a cell or two, and push the robot back from
  /// the jars at its back).
  double solid_margin{0.08};

  template <class V> void visit(V& v) {
    v("enabled", enabled);
    v("floor_margin", floor_margin, config::Range{0.0, 2.0});
    v("solid_margin", solid_margin, config::Range{0.0, 1.0});
  }
};

/// Which cells of a height map (`cm` over `info`, nav_msgs/OccupancyGrid's
/// layout: cm above the floor, -1 unseen) stand for an obstacle: seen at
/// floor_margin or higher, their centre outside solid_margin of every
/// solid. All 0 when the layer is not enabled.
/// @throws std::invalid_argument if cm does not match info.
std::vector<std::uint8_t> seen_obstacle_cells(const grid::GridInfo& info, const std::vector<std::int8_t>& cm,
                                              const std::vector<Solid>& solids, const SeenLayerConfig& config);

/// `map` with every cell occupied (100) whose centre lies in a height-map
/// cell that seen_obstacle_cells counts. Cells of `map` that the height map
/// does not cover keep their value.
/// @throws std::invalid_argument if cm does not match info.
grid::OccupancyGrid with_seen(grid::OccupancyGrid map, const grid::GridInfo& info, const std::vector<std::int8_t>& cm,
                              const std::vector<Solid>& solids, const SeenLayerConfig& config);

/// Euclidean distance (m) from each cell's centre to the nearest obstacle
/// cell's centre (0 on obstacles); obstacles per `inflate`'s rules. Cells
/// with no obstacle anywhere get a large value.
grid::Grid<float> obstacle_distance(const grid::OccupancyGrid& map, const InflationConfig& config);

}  // namespace tiago::mapping
