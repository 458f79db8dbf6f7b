#include "services/planning/astar.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

namespace tiago::planning {

double octile(grid::Cell a, grid::Cell b) {
  const int dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
  return std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy);
}

std::optional<GridPath> AStar::search(const grid::OccupancyGrid& cs, grid::Cell start, grid::Cell goal) {
  const auto& info = cs.info;
  const auto& trav = config_.traversability;
  if (!trav.free(cs, start) || !trav.free(cs, goal)) return std::nullopt;
  if (g_.size() != info.size()) {
    g_.assign(info.size(), 0.0);
    parent_.assign(info.size(), -1);
    visit_.assign(info.size(), 0);
    closed_.assign(info.size(), 0);
    search_ = 0;
  }
  if (++search_ == 0) {  // wrapped: forget every stamp
    std::fill(visit_.begin(), visit_.end(), 0);
    std::fill(closed_.begin(), closed_.end(), 0);
    search_ = 1;
  }
  const double res = info.resolution;
  const double weight = config_.cost_weight / 99.0;
  // Per-cell cost factor, applied to the cell entered.
  auto factor = [&](int idx) {
    const auto v = cs.data[static_cast<std::size_t>(idx)];
    return 1.0 + weight * (v < 0 ? config_.unknown_cost : v);
  };
  struct Open {
    double f, g;
    int idx;
    // Ties on f go to the larger g: the deeper node is nearer the goal.
    bool operator<(const Open& o) const { return f != o.f ? f > o.f : g < o.g; }
  };
  std::priority_queue<Open> open;
  const int s = info.index(start), t = info.index(goal);
  g_[static_cast<std::size_t>(s)] = 0;
  parent_[static_cast<std::size_t>(s)] = -1;
  visit_[static_cast<std::size_t>(s)] = search_;
  open.push({octile(start, goal) * res, 0.0, s});
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  std::size_t expanded = 0;
  while (!open.empty()) {
    const Open top = open.top();
    open.pop();
    const auto u = static_cast<std::size_t>(top.idx);
    if (closed_[u] == search_) continue;  // a stale entry
    closed_[u] = search_;
    ++expanded;
    if (top.idx == t) break;
    const grid::Cell c = info.cell(top.idx);
    bool side_free[4];
    for (int k = 0; k < 8; ++k) {
      const grid::Cell n{c.x + kDx[k], c.y + kDy[k]};
      if (k < 4) {
        side_free[k] = trav.free(cs, n);
        if (!side_free[k]) continue;
      } else {
        // A diagonal step needs both cells it squeezes between.
        const bool x_side = side_free[kDx[k] > 0 ? 0 : 1], y_side = side_free[kDy[k] > 0 ? 2 : 3];
        if (!x_side || !y_side || !trav.free(cs, n)) continue;
      }
      const int ni = info.index(n);
      const auto v = static_cast<std::size_t>(ni);
      if (closed_[v] == search_) continue;
      const double g = top.g + (k < 4 ? res : M_SQRT2 * res) * factor(ni);
      if (visit_[v] == search_ && g_[v] <= g) continue;
      visit_[v] = search_;
      g_[v] = g;
      parent_[v] = top.idx;
      open.push({g + octile(n, goal) * res, g, ni});
    }
  }
  if (closed_[static_cast<std::size_t>(t)] != search_) return std::nullopt;
  GridPath path;
  path.expanded = expanded;
  path.cost = g_[static_cast<std::size_t>(t)];
  for (int i = t; i != -1; i = parent_[static_cast<std::size_t>(i)]) path.cells.push_back(info.cell(i));
  std::reverse(path.cells.begin(), path.cells.end());
  return path;
}

}  // namespace tiago::planning
