#include "services/mapping/cspace.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace tiago::mapping {

namespace {

bool is_obstacle(std::int8_t v, const InflationConfig& c) {
  return v < 0 ? c.unknown_is_obstacle : v >= c.occupied_from;
}

}  // namespace

grid::Grid<float> obstacle_distance(const grid::OccupancyGrid& map, const InflationConfig& config) {
  const auto& info = map.info;
  // distanceTransform measures, for each non-zero pixel, the distance to the
  // nearest zero pixel; DIST_MASK_PRECISE makes it exact Euclidean
  // (Felzenszwalb and Huttenlocher, 2004).
  cv::Mat free(info.height, info.width, CV_8U);
  for (int i = 0; i < static_cast<int>(map.data.size()); ++i)
    free.data[i] = is_obstacle(map.data[static_cast<std::size_t>(i)], config) ? 0 : 1;
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  grid::Grid<float> out(info, 0.0f);
  const auto res = static_cast<float>(info.resolution);
  for (std::size_t i = 0; i < out.data.size(); ++i) out.data[i] = dist.ptr<float>()[i] * res;
  return out;
}

grid::OccupancyGrid inflate(const grid::OccupancyGrid& map, const InflationConfig& config) {
  const auto dist = obstacle_distance(map, config);
  const double inscribed = config.robot_radius + config.margin;
  const double half = map.info.resolution / 2;
  grid::OccupancyGrid out(map.info, grid::kFree);
  for (std::size_t i = 0; i < out.data.size(); ++i) {
    if (map.data[i] < 0 && !config.unknown_is_obstacle) {
      out.data[i] = grid::kUnknown;
      continue;
    }
    const double clearance = dist.data[i] - half;
    if (clearance < inscribed) {
      out.data[i] = grid::kOccupied;
    } else if (clearance < config.cost_radius) {
      const double cost = 99.0 * std::exp(-config.cost_scaling * (clearance - inscribed));
      out.data[i] = static_cast<std::int8_t>(std::clamp(std::lround(cost), 1L, 99L));
    }
  }
  return out;
}

grid::OccupancyGrid with_solids(grid::OccupancyGrid map, const std::vector<Solid>& solids) {
  for (const auto& r : solids) {
    const auto a = map.info.cell_of(r.lo), b = map.info.cell_of(r.hi);
    for (int y = std::max(0, a.y); y <= std::min(map.info.height - 1, b.y); ++y)
      for (int x = std::max(0, a.x); x <= std::min(map.info.width - 1, b.x); ++x) {
        const Eigen::Vector2d c = map.info.centre({x, y});
        if ((c.array() >= r.lo.array()).all() && (c.array() <= r.hi.array()).all()) map[{x, y}] = grid::kOccupied;
      }
  }
  return map;
}

}  // namespace tiago::mapping
