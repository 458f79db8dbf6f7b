#include "services/bt/frontiers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>

namespace tiago::bt {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};

bool passable(const grid::OccupancyGrid& g, grid::Cell c, int blocked_from) {
  if (!g.info.contains(c)) return false;
  const int v = g[c];
  return v >= 0 && v < blocked_from;
}

}  // namespace

grid::Grid<float> walk_distances(const grid::OccupancyGrid& cs, const Eigen::Vector2d& from, int blocked_from,
                                 double start_search) {
  grid::Grid<float> dist(cs.info, kInf);
  const auto& info = cs.info;
  const grid::Cell at = info.cell_of(from);
  const int r = static_cast<int>(std::ceil(start_search / info.resolution));
  std::optional<grid::Cell> start;
  long best = static_cast<long>(r) * r + 1;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const long d2 = static_cast<long>(dx) * dx + static_cast<long>(dy) * dy;
      const grid::Cell c{at.x + dx, at.y + dy};
      if (d2 < best && passable(cs, c, blocked_from)) {
        best = d2;
        start = c;
      }
    }
  if (!start) return dist;
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist.data[static_cast<std::size_t>(info.index(*start))] = 0;
  open.push({0.0F, info.index(*start)});
  const auto res = static_cast<float>(info.resolution);
  while (!open.empty()) {
    const auto [d, idx] = open.top();
    open.pop();
    if (d > dist.data[static_cast<std::size_t>(idx)]) continue;
    const grid::Cell c = info.cell(idx);
    for (int k = 0; k < 8; ++k) {
      const grid::Cell n{c.x + kDx[k], c.y + kDy[k]};
      if (!passable(cs, n, blocked_from)) continue;
      if (k >= 4 && (!passable(cs, {c.x + kDx[k], c.y}, blocked_from) ||
                     !passable(cs, {c.x, c.y + kDy[k]}, blocked_from)))
        continue;
      const float nd = d + res * (k < 4 ? 1.0F : static_cast<float>(M_SQRT2));
      auto& slot = dist.data[static_cast<std::size_t>(info.index(n))];
      if (nd < slot) {
        slot = nd;
        open.push({nd, info.index(n)});
      }
    }
  }
  return dist;
}

std::vector<Frontier> find_frontiers(const grid::OccupancyGrid& cs, const Eigen::Vector2d& robot,
                                     const FrontierConfig& config) {
  const auto& info = cs.info;
  const auto dist = walk_distances(cs, robot, config.blocked_from, config.start_search);
  auto unknown = [&](grid::Cell c) { return info.contains(c) && cs[c] < 0; };
  std::vector<char> is_frontier(info.size(), 0);
  for (int i = 0; i < static_cast<int>(info.size()); ++i) {
    if (!std::isfinite(dist.data[static_cast<std::size_t>(i)])) continue;
    const grid::Cell c = info.cell(i);
    for (int k = 0; k < 4; ++k)
      if (unknown({c.x + kDx[k], c.y + kDy[k]})) {
        is_frontier[static_cast<std::size_t>(i)] = 1;
        break;
      }
  }
  std::vector<Frontier> out;
  std::vector<char> seen(info.size(), 0);
  const int view = static_cast<int>(std::ceil(config.view_radius / info.resolution));
  const double cell_area = info.resolution * info.resolution;
  for (int i = 0; i < static_cast<int>(info.size()); ++i) {
    if (!is_frontier[static_cast<std::size_t>(i)] || seen[static_cast<std::size_t>(i)]) continue;
    // One frontier: the 8-connected frontier cells reached from this one.
    std::vector<int> cells{i};
    seen[static_cast<std::size_t>(i)] = 1;
    for (std::size_t head = 0; head < cells.size(); ++head) {
      const grid::Cell c = info.cell(cells[head]);
      for (int k = 0; k < 8; ++k) {
        const grid::Cell n{c.x + kDx[k], c.y + kDy[k]};
        if (!info.contains(n)) continue;
        const auto j = static_cast<std::size_t>(info.index(n));
        if (is_frontier[j] && !seen[j]) {
          seen[j] = 1;
          cells.push_back(info.index(n));
        }
      }
    }
    Frontier f;
    f.length = static_cast<double>(cells.size()) * info.resolution;
    if (f.length < config.min_length) continue;
    for (int c : cells) f.centroid += info.centre(info.cell(c));
    f.centroid /= static_cast<double>(cells.size());
    int goal = cells.front();
    double best = std::numeric_limits<double>::infinity();
    for (int c : cells) {
      const double d2 = (info.centre(info.cell(c)) - f.centroid).squaredNorm();
      if (d2 < best) {
        best = d2;
        goal = c;
      }
    }
    f.goal = info.centre(info.cell(goal));
    f.path = dist.data[static_cast<std::size_t>(goal)];
    const grid::Cell g = info.cell(goal);
    int hidden = 0;
    for (int dy = -view; dy <= view; ++dy)
      for (int dx = -view; dx <= view; ++dx)
        if (dx * dx + dy * dy <= view * view && unknown({g.x + dx, g.y + dy})) ++hidden;
    f.gain = hidden * cell_area;
    f.score = f.gain / (1.0 + f.path / config.cost_length);
    out.push_back(f);
  }
  std::stable_sort(out.begin(), out.end(), [](const Frontier& a, const Frontier& b) {
    return a.score != b.score ? a.score > b.score : a.path < b.path;
  });
  return out;
}

}  // namespace tiago::bt
