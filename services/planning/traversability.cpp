#include "services/planning/traversability.hpp"

namespace tiago::planning {

bool Traversability::segment_free(const grid::OccupancyGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                  int max_cost) const {
  return grid::walk_segment(g.info, a, b, [&](grid::Cell c) {
    return free(g, c) && (max_cost >= 100 || g[c] <= max_cost);
  });
}

}  // namespace tiago::planning
