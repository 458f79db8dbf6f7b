#pragma once
/// @file
/// Where to look next when the room is not known yet: frontier-based
/// exploration (B. Yamauchi, "A frontier-based approach for autonomous
/// exploration", CIRA 1997) on the configuration space, searched outwards
/// from the robot as in the wavefront frontier detector (M. Keidar and
/// G. A. Kaminka, "Efficient frontier detection for robot exploration",
/// IJRR 33(2), 2014): only frontiers the robot can drive to are found.
/// Knows nothing of DDS.
///
/// A frontier cell is a cell the robot's centre may occupy (cspace value
/// 0..blocked_from-1) next to (4-neighbourhood) a cell not seen yet (-1).
/// Frontier cells reached from the robot over such cells are grouped into
/// 8-connected frontiers. Each is scored by what it would show against
/// what it costs to get there:
///
///     score = gain / (1 + path / cost_length)
///
/// with gain the unseen floor (m^2) within `view_radius` of the frontier's
/// goal and path the length (m) of the shortest 8-connected walk there over
/// free cells. Frontiers shorter than `min_length` are left out: a few
/// cells the lidar missed (a dropped beam, a corner) are not worth a trip.
/// The room counts as explored when no frontier is left.

#include "common/grid/grid.hpp"

#include <Eigen/Core>

#include <vector>

namespace tiago::bt {

struct FrontierConfig {
  int blocked_from{100};     ///< cspace values from which the robot's centre may not be
  double min_length{0.25};   ///< m of frontier (cells times resolution) for it to count
  double view_radius{1.5};   ///< m round the goal over which unseen floor is counted as gain
  double cost_length{3.0};   ///< m of path that halve a frontier's score
  double start_search{0.5};  ///< m: how far from the robot a free cell to start from is sought
};

struct Frontier {
  Eigen::Vector2d goal{0, 0};      ///< world, m: the frontier's cell nearest its centroid
  Eigen::Vector2d centroid{0, 0};  ///< world, m
  double length{0};                ///< m: cells times the resolution
  double path{0};                  ///< m from the robot to the goal over free cells
  double gain{0};                  ///< m^2 of unseen floor within view_radius of the goal
  double score{0};
};

/// The frontiers reachable from `robot` (world, m) on `cspace`, best score
/// first (ties: the nearer first, then the lower cell index, so that the
/// order is the same on every run). Empty if there is none, or no free cell
/// within start_search of the robot.
std::vector<Frontier> find_frontiers(const grid::OccupancyGrid& cspace, const Eigen::Vector2d& robot,
                                     const FrontierConfig& config = {});

/// Shortest walk lengths (m) over cells below `blocked_from` from the free
/// cell nearest `from` (within `start_search` m), 8-connected, diagonal
/// steps not cutting a blocked corner; +inf where unreachable. All +inf if
/// no start cell is found. Unseen cells are never entered.
grid::Grid<float> walk_distances(const grid::OccupancyGrid& cspace, const Eigen::Vector2d& from, int blocked_from,
                                 double start_search);

}  // namespace tiago::bt
