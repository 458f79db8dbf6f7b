#pragma once
/// @file
/// What every planner agrees on: which cells of the configuration space
/// the robot's centre may occupy, and when a straight segment between two
/// points stays on such cells. A* and the OMPL planners use this one test,
/// so their paths can be compared. Knows nothing of DDS.

#include "common/grid/grid.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace tiago::planning {

struct Traversability {
  int blocked_from{100};      ///< cspace values from which a cell is not traversable
  bool unknown_blocks{true};  ///< -1 cells are not traversable

  bool free(std::int8_t v) const { return v < 0 ? !unknown_blocks : v < blocked_from; }
  bool free(const grid::OccupancyGrid& g, grid::Cell c) const { return g.info.contains(c) && free(g[c]); }
  bool free(const grid::OccupancyGrid& g, const Eigen::Vector2d& p) const { return free(g, g.info.cell_of(p)); }

  /// True if every cell the segment a-b touches is traversable and, when
  /// `max_cost` < 100, costs at most `max_cost`.
  bool segment_free(const grid::OccupancyGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                    int max_cost = 100) const;
};

}  // namespace tiago::planning
