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
  if (path.size() < 3) return;
  auto clear = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return trav.segment_free(cs, a, b, max_cost); };
  // A corner where the path wraps round a rounded obstacle (an inflated
  // post) needs several vertices: put one every few cells, let each slide
  // towards the midpoint of its neighbours as far as its two segments stay
  // free (an elastic band that only ever shortens), then drop the vertices
  // that are not needed.
  const double spacing = 4 * cs.info.resolution;
  Waypoints dense{path.front()};
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d d = path[i] - path[i - 1];
    const int pieces = std::max(1, static_cast<int>(std::ceil(d.norm() / spacing)));
    for (int k = 1; k <= pieces; ++k) dense.push_back(path[i - 1] + (static_cast<double>(k) / pieces) * d);
  }
  for (int pass = 0; pass < passes; ++pass) {
    double gained = 0;
    for (std::size_t i = 1; i + 1 < dense.size(); ++i) {
      const Eigen::Vector2d& a = dense[i - 1];
      const Eigen::Vector2d& b = dense[i + 1];
      const Eigen::Vector2d p = dense[i];
      const Eigen::Vector2d target = 0.5 * (a + b);
      double lo = 0, hi = 1;
      for (int k = 0; k < 8; ++k) {
        const double mid = 0.5 * (lo + hi);
        const Eigen::Vector2d q = p + mid * (target - p);
        (clear(a, q) && clear(q, b) ? lo : hi) = mid;
      }
      if (lo == 0) continue;
      const Eigen::Vector2d q = p + lo * (target - p);
      const double before = (p - a).norm() + (b - p).norm(), after = (q - a).norm() + (b - q).norm();
      if (after < before) {
        dense[i] = q;
        gained += before - after;
      }
    }
    if (gained < 1e-4) break;
  }
  // Keep a vertex only where its neighbours do not see each other.
  Waypoints out{dense.front()};
  for (std::size_t i = 1; i + 1 < dense.size(); ++i)
    if (!clear(out.back(), dense[i + 1])) out.push_back(dense[i]);
  out.push_back(dense.back());
  path.swap(out);
}

}  // namespace tiago::planning
