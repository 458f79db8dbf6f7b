#include "tests/eval/world_raster.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace tiago::eval {

namespace {

using Corners = std::array<Eigen::Vector2d, 4>;

/// Separating-axis test of two convex quadrilaterals.
bool overlap(const Corners& a, const Corners& b) {
  for (const Corners* p : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = (*p)[(i + 1) % 4] - (*p)[i];
      const Eigen::Vector2d n(-e.y(), e.x());
      auto span = [&](const Corners& q) {
        double lo = INFINITY, hi = -INFINITY;
        for (const auto& v : q) {
          lo = std::min(lo, n.dot(v));
          hi = std::max(hi, n.dot(v));
        }
        return std::pair{lo, hi};
      };
      const auto [alo, ahi] = span(a);
      const auto [blo, bhi] = span(b);
      // Touching edges do not count: a cell beside a wall is not in it.
      if (ahi <= blo + 1e-9 || bhi <= alo + 1e-9) return false;
    }
  return true;
}

}  // namespace

grid::OccupancyGrid rasterise(const sim::World& world, const grid::GridInfo& info, double z) {
  grid::OccupancyGrid out(info, grid::kFree);
  for (const auto& f : world.fixtures) {
    const Eigen::Vector3d c = f.pose.translation();
    if (z < c.z() - f.size.z() / 2 || z > c.z() + f.size.z() / 2) continue;
    // Fixtures turn about z only: their cross-section is a rectangle.
    Corners box;
    int k = 0;
    for (double sx : {-0.5, 0.5})
      for (double sy : {-0.5, 0.5}) {
        const Eigen::Vector3d p = f.pose * Eigen::Vector3d(sx * f.size.x(), sy * f.size.y(), 0);
        box[static_cast<std::size_t>(k++)] = p.head<2>();
      }
    std::swap(box[2], box[3]);  // in order around the rectangle
    Eigen::Vector2d lo = box[0], hi = box[0];
    for (const auto& v : box) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const grid::Cell c0 = info.cell_of(lo), c1 = info.cell_of(hi);
    for (int y = std::max(0, c0.y); y <= std::min(info.height - 1, c1.y); ++y)
      for (int x = std::max(0, c0.x); x <= std::min(info.width - 1, c1.x); ++x) {
        const Eigen::Vector2d o = info.origin + info.resolution * Eigen::Vector2d(x, y);
        const double s = info.resolution;
        const Corners cell{o, o + Eigen::Vector2d(s, 0), o + Eigen::Vector2d(s, s), o + Eigen::Vector2d(0, s)};
        if (overlap(box, cell)) out[{x, y}] = grid::kOccupied;
      }
  }
  return out;
}

grid::OccupancyGrid perfect_cspace(const sim::World& world, double resolution,
                                   const mapping::InflationConfig& inflation) {
  return mapping::inflate(rasterise(world, grid::covering(world.min, world.max, resolution), kLidarHeight), inflation);
}

MapAgreement compare(const grid::OccupancyGrid& map, const grid::OccupancyGrid& world, const Eigen::Vector2d& inside,
                     int occupied_from) {
  if (!(map.info == world.info)) throw std::invalid_argument("compare: the map and the world raster differ in shape");
  const auto& info = map.info;
  const grid::Cell seed = info.cell_of(inside);
  if (!info.contains(seed) || world[seed] >= grid::kOccupied)
    throw std::invalid_argument("compare: the point inside the room is not on its floor");
  // The room's floor: world-free cells joined to `inside` by sides.
  std::vector<std::uint8_t> floor(info.size(), 0);
  std::vector<grid::Cell> todo{seed};
  floor[static_cast<std::size_t>(info.index(seed))] = 1;
  while (!todo.empty()) {
    const grid::Cell c = todo.back();
    todo.pop_back();
    for (const grid::Cell n : {grid::Cell{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}}) {
      if (!info.contains(n) || world[n] >= grid::kOccupied) continue;
      auto& f = floor[static_cast<std::size_t>(info.index(n))];
      if (!f) {
        f = 1;
        todo.push_back(n);
      }
    }
  }
  MapAgreement a;
  std::size_t floor_cells = 0, floor_known = 0, map_wrong = 0;
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      const grid::Cell c{x, y};
      const auto i = static_cast<std::size_t>(info.index(c));
      const bool m = map[c] >= occupied_from;
      a.map_occupied += m;
      if (world[c] < grid::kOccupied) {
        map_wrong += m;
        if (floor[i]) {
          ++floor_cells;
          floor_known += map[c] >= 0;
        }
        continue;
      }
      bool visible = false;
      for (const grid::Cell n : {grid::Cell{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}})
        visible = visible || (info.contains(n) && floor[static_cast<std::size_t>(info.index(n))] && map[n] >= 0);
      a.world_visible += visible;
      a.both += visible && m;
    }
  // Map cells inside an obstacle but on no visible face (a corner seen
  // edge-on, say) are neither right nor wrong: they stay out of the union.
  const std::size_t uni = a.world_visible + map_wrong;
  a.iou = uni ? static_cast<double>(a.both) / static_cast<double>(uni) : 0.0;
  a.coverage = floor_cells ? static_cast<double>(floor_known) / static_cast<double>(floor_cells) : 0.0;
  return a;
}

}  // namespace tiago::eval
