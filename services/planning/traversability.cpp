#include "services/planning/traversability.hpp"

#include <cmath>
#include <cstdlib>

namespace tiago::planning {

bool Traversability::segment_free(const grid::OccupancyGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                  int max_cost) const {
  const auto& info = g.info;
  auto ok = [&](grid::Cell c) {
    if (!free(g, c)) return false;
    return max_cost >= 100 || g[c] <= max_cost;
  };
  // Every cell the segment passes through (Amanatides and Woo, 1987); when
  // it passes exactly through a corner both side cells are tested, so a
  // segment never slips diagonally between two blocked cells.
  grid::Cell c = info.cell_of(a);
  const grid::Cell last = info.cell_of(b);
  if (!ok(c)) return false;
  const Eigen::Vector2d d = b - a;
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  const double res = info.resolution;
  const Eigen::Vector2d corner = info.origin + res * Eigen::Vector2d(c.x + (sx > 0), c.y + (sy > 0));
  double tx = d.x() != 0 ? (corner.x() - a.x()) / d.x() : INFINITY;
  double ty = d.y() != 0 ? (corner.y() - a.y()) / d.y() : INFINITY;
  const double dtx = d.x() != 0 ? res / std::abs(d.x()) : INFINITY;
  const double dty = d.y() != 0 ? res / std::abs(d.y()) : INFINITY;
  int steps = std::abs(last.x - c.x) + std::abs(last.y - c.y);
  while (!(c == last) && steps-- > 0) {
    if (std::abs(tx - ty) < 1e-12) {
      if (!ok({c.x + sx, c.y}) || !ok({c.x, c.y + sy})) return false;
      c.x += sx;
      c.y += sy;
      tx += dtx;
      ty += dty;
      --steps;
    } else if (tx < ty) {
      c.x += sx;
      tx += dtx;
    } else {
      c.y += sy;
      ty += dty;
    }
    if (!ok(c)) return false;
  }
  return true;
}

}  // namespace tiago::planning
