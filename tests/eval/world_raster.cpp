#include "tests/eval/world_raster.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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

/// The cell of `inside`, checked to be on the floor.
grid::Cell floor_seed(const grid::OccupancyGrid& world, const Eigen::Vector2d& inside) {
  const grid::Cell seed = world.info.cell_of(inside);
  if (!world.info.contains(seed) || world[seed] >= grid::kOccupied)
    throw std::invalid_argument("compare: the point inside the room is not on its floor");
  return seed;
}

/// The room's floor: world-free cells joined to `seed` by sides.
std::vector<std::uint8_t> room_floor(const grid::OccupancyGrid& world, grid::Cell seed) {
  const auto& info = world.info;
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
  return floor;
}

/// A world obstacle cell with a side on a floor cell the map has seen.
bool visible(const grid::OccupancyGrid& map, const grid::OccupancyGrid& world, const std::vector<std::uint8_t>& floor,
             grid::Cell c) {
  if (world[c] < grid::kOccupied) return false;
  for (const grid::Cell n : {grid::Cell{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}})
    if (world.info.contains(n) && floor[static_cast<std::size_t>(world.info.index(n))] && map[n] >= 0) return true;
  return false;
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

namespace {

enum class Verdict { kFloor, kUnknown, kFound, kMissed, kWrong, kObstacle, kOutside };

/// What each cell says about the map: see compare().
std::vector<Verdict> judge(const grid::OccupancyGrid& map, const grid::OccupancyGrid& world,
                           const Eigen::Vector2d& inside, int tolerance, int occupied_from) {
  if (!(map.info == world.info)) throw std::invalid_argument("compare: the map and the world raster differ in shape");
  const auto& info = map.info;
  const auto floor = room_floor(world, floor_seed(world, inside));
  auto near = [&](grid::Cell c, auto&& pred) {
    for (int dy = -tolerance; dy <= tolerance; ++dy)
      for (int dx = -tolerance; dx <= tolerance; ++dx) {
        const grid::Cell n{c.x + dx, c.y + dy};
        if (info.contains(n) && pred(n)) return true;
      }
    return false;
  };
  auto occupied = [&](grid::Cell n) { return map[n] >= occupied_from; };
  auto obstacle = [&](grid::Cell n) { return world[n] >= grid::kOccupied; };
  std::vector<Verdict> out(info.size(), Verdict::kOutside);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      const grid::Cell c{x, y};
      auto& v = out[static_cast<std::size_t>(info.index(c))];
      if (world[c] >= grid::kOccupied) {
        v = !visible(map, world, floor, c) ? Verdict::kObstacle
            : near(c, occupied)            ? Verdict::kFound
                                           : Verdict::kMissed;
      } else if (occupied(c)) {
        // A hit beside a face, within the tolerance, is neither right nor wrong.
        v = !near(c, obstacle) ? Verdict::kWrong : floor[static_cast<std::size_t>(info.index(c))] ? Verdict::kFloor : Verdict::kOutside;
      } else if (floor[static_cast<std::size_t>(info.index(c))]) {
        v = map[c] >= 0 ? Verdict::kFloor : Verdict::kUnknown;
      }
    }
  return out;
}

}  // namespace

MapAgreement compare(const grid::OccupancyGrid& map, const grid::OccupancyGrid& world, const Eigen::Vector2d& inside,
                     int tolerance, int occupied_from) {
  const auto verdicts = judge(map, world, inside, tolerance, occupied_from);
  MapAgreement a;
  std::size_t wrong = 0, floor_known = 0, floor_unknown = 0;
  for (std::size_t i = 0; i < verdicts.size(); ++i) {
    a.map_occupied += map.data[i] >= occupied_from;
    switch (verdicts[i]) {
      case Verdict::kFound: ++a.world_visible; ++a.both; break;
      case Verdict::kMissed: ++a.world_visible; break;
      case Verdict::kWrong: ++wrong; break;
      case Verdict::kFloor: ++floor_known; break;
      case Verdict::kUnknown: ++floor_unknown; break;
      case Verdict::kObstacle:
      case Verdict::kOutside: break;
    }
  }
  const std::size_t uni = a.world_visible + wrong;
  a.iou = uni ? static_cast<double>(a.both) / static_cast<double>(uni) : 0.0;
  const std::size_t floor = floor_known + floor_unknown;
  a.coverage = floor ? static_cast<double>(floor_known) / static_cast<double>(floor) : 0.0;
  return a;
}

void write_comparison_png(const std::string& path, const grid::OccupancyGrid& map, const grid::OccupancyGrid& world,
                          const Eigen::Vector2d& inside, int scale, int tolerance, int occupied_from) {
  const auto verdicts = judge(map, world, inside, tolerance, occupied_from);
  const auto& info = map.info;
  cv::Mat img(info.height, info.width, CV_8UC3);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x) {
      cv::Vec3b bgr{160, 160, 160};
      switch (verdicts[static_cast<std::size_t>(info.index({x, y}))]) {
        case Verdict::kFloor: bgr = {255, 255, 255}; break;
        case Verdict::kUnknown: bgr = {160, 160, 160}; break;
        case Verdict::kFound: bgr = {0, 170, 0}; break;
        case Verdict::kMissed: bgr = {255, 80, 0}; break;
        case Verdict::kWrong: bgr = {0, 0, 230}; break;
        case Verdict::kObstacle: bgr = {70, 70, 70}; break;
        case Verdict::kOutside: bgr = {200, 200, 200}; break;
      }
      img.at<cv::Vec3b>(info.height - 1 - y, x) = bgr;
    }
  cv::Mat big;
  cv::resize(img, big, cv::Size(), scale, scale, cv::INTER_NEAREST);
  if (!cv::imwrite(path, big)) throw std::runtime_error("could not write " + path);
}

}  // namespace tiago::eval
