#include "services/planning/path_shortening.hpp"

#include <algorithm>

namespace tiago::planning {

double length(const Waypoints& path) {
  double l = 0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

Waypoints shorten(const grid::OccupancyGrid& cs, const Traversability& trav, const std::vector<grid::Cell>& cells,
                  const Eigen::Vector2d& start, const Eigen::Vector2d& goal) {
  Waypoints out{start};
  if (cells.size() < 2) {
    if (goal != start) out.push_back(goal);
    return out;
  }
  auto point = [&](std::size_t i) {
    if (i == 0) return start;
    if (i + 1 == cells.size()) return goal;
    return cs.info.centre(cells[i]);
  };
  std::size_t anchor = 0;
  while (anchor + 1 < cells.size()) {
    // The dearest cell so far bounds what a shortcut may cross.
    int worst = std::max<int>(0, cs[cells[anchor]]);
    std::size_t next = anchor + 1;
    for (std::size_t j = anchor + 1; j < cells.size(); ++j) {
      worst = std::max<int>(worst, cs[cells[j]]);
      if (!trav.segment_free(cs, point(anchor), point(j), worst)) break;
      next = j;
    }
    out.push_back(point(next));
    anchor = next;
  }
  return out;
}

void pull_taut(const grid::OccupancyGrid& cs, const Traversability& trav, Waypoints& path, int max_cost, int passes) {
  auto clear = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return trav.segment_free(cs, a, b, max_cost); };
  for (int pass = 0; pass < passes && path.size() > 2; ++pass) {
    bool moved = false;
    for (std::size_t i = 1; i + 1 < path.size(); ++i) {
      const Eigen::Vector2d& a = path[i - 1];
      const Eigen::Vector2d& b = path[i + 1];
      if (clear(a, b)) {  // the corner is not needed at all
        path.erase(path.begin() + static_cast<long>(i));
        --i;
        moved = true;
        continue;
      }
      // Slide the corner towards the midpoint of its neighbours: the
      // furthest free position along that line, found by bisection.
      const Eigen::Vector2d p = path[i];
      const Eigen::Vector2d target = 0.5 * (a + b);
      double lo = 0, hi = 1;
      for (int k = 0; k < 12; ++k) {
        const double mid = 0.5 * (lo + hi);
        const Eigen::Vector2d q = p + mid * (target - p);
        (clear(a, q) && clear(q, b) ? lo : hi) = mid;
      }
      if (lo > 0) {
        const Eigen::Vector2d q = p + lo * (target - p);
        if ((q - a).norm() + (b - q).norm() < (p - a).norm() + (b - p).norm() - 1e-9) {
          path[i] = q;
          moved = true;
        }
      }
    }
    if (!moved) break;
  }
}

}  // namespace tiago::planning
