#pragma once
/// @file
/// A* over a configuration space (Hart, Nilsson and Raphael, "A Formal Basis
/// for the Heuristic Determination of Minimum Cost Paths", 1968), on the
/// 8-connected grid. A step costs its length times (1 + cost_weight *
/// cspace value / 99), so paths keep away from walls when the weight is
/// positive. The heuristic is the octile distance: the length of the
/// shortest 8-connected path on an empty grid, which no step's cost can
/// undercut (the factor is at least 1), so it is admissible; it obeys the
/// triangle inequality over single steps, so it is consistent and every
/// cell is expanded once. Diagonal steps may not cut an obstacle's corner.
/// Knows nothing of DDS.

#include "services/planning/traversability.hpp"

#include <optional>
#include <vector>

namespace tiago::planning {

struct AStarConfig {
  double cost_weight{2.0};  ///< extra cost per metre in a cell of cspace value 99
  int unknown_cost{50};     ///< the cspace value an unseen cell costs as, where it is traversable
  Traversability traversability;
};

struct GridPath {
  std::vector<grid::Cell> cells;  ///< start to goal, each the neighbour of the last
  double cost{0};                 ///< in the search's cost model, m
  std::size_t expanded{0};        ///< cells taken off the open list
};

/// A reusable search: the buffers are sized once per grid shape, so
/// repeated queries on one map allocate nothing.
class AStar {
 public:
  explicit AStar(AStarConfig config = {}) : config_(config) {}

  /// The cheapest path from `start` to `goal`, or nothing if there is none.
  /// Both cells must be traversable (else nothing is returned).
  std::optional<GridPath> search(const grid::OccupancyGrid& cspace, grid::Cell start, grid::Cell goal);

  const AStarConfig& config() const { return config_; }

 private:
  AStarConfig config_;
  std::vector<double> g_;
  std::vector<int> parent_;
  std::vector<std::uint32_t> visit_;  ///< search number in which g_/parent_ were set
  std::vector<std::uint32_t> closed_;
  std::uint32_t search_{0};
};

/// The octile distance in cells between two cells.
double octile(grid::Cell a, grid::Cell b);

}  // namespace tiago::planning
