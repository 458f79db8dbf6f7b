#pragma once
/// @file
/// A 2-D grid laid over the world's floor: the shape shared by the
/// occupancy map, the configuration space and the planners. Cell (0, 0)
/// is the one whose lower-left corner is `origin`; x grows along the world
/// x axis, y along world y; data is row-major (index = y * width + x), as in
/// nav_msgs/OccupancyGrid. Knows nothing of DDS.

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace tiago::grid {

struct Cell {
  int x{0}, y{0};
  friend bool operator==(const Cell&, const Cell&) = default;
};

struct GridInfo {
  double resolution{0.025};           ///< m per cell side
  Eigen::Vector2d origin{0.0, 0.0};   ///< world position of cell (0, 0)'s lower-left corner, m
  int width{0};                       ///< cells along x
  int height{0};                      ///< cells along y

  /// The cell holding a world point (which may lie outside the grid).
  Cell cell_of(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - origin.x()) / resolution)),
            static_cast<int>(std::floor((p.y() - origin.y()) / resolution))};
  }
  /// The world position of a cell's centre, m.
  Eigen::Vector2d centre(Cell c) const {
    return origin + resolution * Eigen::Vector2d(c.x + 0.5, c.y + 0.5);
  }
  bool contains(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height; }
  int index(Cell c) const { return c.y * width + c.x; }
  Cell cell(int index) const { return {index % width, index / width}; }
  std::size_t size() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  Eigen::Vector2d max() const { return origin + resolution * Eigen::Vector2d(width, height); }
  friend bool operator==(const GridInfo&, const GridInfo&) = default;
};

/// The grid covering the rectangle [min, max] of the world, whole cells.
/// @throws std::invalid_argument if the resolution is not positive or the
/// rectangle is empty.
inline GridInfo covering(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double resolution) {
  if (!(resolution > 0)) throw std::invalid_argument("grid resolution must be positive");
  if (!(max.x() > min.x() && max.y() > min.y())) throw std::invalid_argument("grid rectangle is empty");
  GridInfo info;
  info.resolution = resolution;
  info.origin = min;
  info.width = static_cast<int>(std::ceil((max.x() - min.x()) / resolution - 1e-9));
  info.height = static_cast<int>(std::ceil((max.y() - min.y()) / resolution - 1e-9));
  return info;
}

/// Visits, from a to b, every cell the segment a-b passes through
/// (Amanatides and Woo, "A fast voxel traversal algorithm for ray tracing",
/// 1987), the cells of a and b included and in order. Where the segment
/// passes exactly through a cell corner, both cells beside the corner are
/// visited before the diagonal one, so that a segment never slips between
/// two cells that meet at a corner. `visit(Cell)` returns false to stop the
/// walk; the function returns false if it was stopped. Cells may lie
/// outside the grid.
template <class Visit>
bool walk_segment(const GridInfo& info, const Eigen::Vector2d& a, const Eigen::Vector2d& b, Visit&& visit) {
  Cell c = info.cell_of(a);
  const Cell last = info.cell_of(b);
  if (!visit(c)) return false;
  const Eigen::Vector2d d = b - a;
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  const double res = info.resolution;
  const Eigen::Vector2d corner = info.origin + res * Eigen::Vector2d(c.x + (sx > 0), c.y + (sy > 0));
  double tx = d.x() != 0 ? (corner.x() - a.x()) / d.x() : INFINITY;
  double ty = d.y() != 0 ? (corner.y() - a.y()) / d.y() : INFINITY;
  const double dtx = d.x() != 0 ? res / std::abs(d.x()) : INFINITY;
  const double dty = d.y() != 0 ? res / std::abs(d.y()) : INFINITY;
  // One step per cell boundary crossed at most: a guard against rounding.
  int steps = std::abs(last.x - c.x) + std::abs(last.y - c.y);
  while (!(c == last) && steps-- > 0) {
    if (std::abs(tx - ty) < 1e-12) {
      if (!visit(Cell{c.x + sx, c.y}) || !visit(Cell{c.x, c.y + sy})) return false;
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
    if (!visit(c)) return false;
  }
  return true;
}

/// Values of type T over a GridInfo.
template <class T>
struct Grid {
  GridInfo info;
  std::vector<T> data;

  Grid() = default;
  Grid(const GridInfo& i, T fill) : info(i), data(i.size(), fill) {}

  T& operator[](Cell c) { return data[static_cast<std::size_t>(info.index(c))]; }
  const T& operator[](Cell c) const { return data[static_cast<std::size_t>(info.index(c))]; }
  /// The value at a cell, or `outside` if the cell is not in the grid.
  T at_or(Cell c, T outside) const { return info.contains(c) ? (*this)[c] : outside; }
};

/// Occupancy as in nav_msgs/OccupancyGrid: -1 unknown, 0 free .. 100 occupied.
/// In the configuration space 100 means "the robot's centre may not be
/// here", 99 (kPassOnly) "only on the way through", and 1..98 is the cost
/// of being close to an obstacle.
using OccupancyGrid = Grid<std::int8_t>;
inline constexpr std::int8_t kUnknown = -1;
inline constexpr std::int8_t kFree = 0;
inline constexpr std::int8_t kOccupied = 100;
/// In a configuration space: a cell the robot's centre may cross but not
/// stop or turn on (its footprint clears the obstacles, by less than its
/// margin); below it, costs up to kHighestCost.
inline constexpr std::int8_t kPassOnly = 99;
inline constexpr std::int8_t kHighestCost = 98;

}  // namespace tiago::grid
