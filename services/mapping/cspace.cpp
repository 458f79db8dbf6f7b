#include "services/mapping/cspace.hpp"

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
  const double passing = config.robot_radius + std::min(config.pass_margin, config.margin);
  const double half = map.info.resolution / 2;
  grid::OccupancyGrid out(map.info, grid::kFree);
  for (std::size_t i = 0; i < out.data.size(); ++i) {
    if (map.data[i] < 0 && !config.unknown_is_obstacle) {
      out.data[i] = grid::kUnknown;
      continue;
    }
    const double clearance = dist.data[i] - half;
    if (clearance < passing) {
      out.data[i] = grid::kOccupied;
    } else if (clearance < inscribed) {
      out.data[i] = grid::kPassOnly;
    } else if (clearance < config.cost_radius) {
      const double cost = 99.0 * std::exp(-config.cost_scaling * (clearance - inscribed));
      out.data[i] = static_cast<std::int8_t>(std::clamp(std::lround(cost), 1L, long{grid::kHighestCost}));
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

std::vector<std::uint8_t> seen_obstacle_cells(const grid::GridInfo& info, const std::vector<std::int8_t>& cm,
                                              const std::vector<Solid>& solids, const SeenLayerConfig& config) {
  if (cm.size() != info.size())
    throw std::invalid_argument(fmt::format("seen layer: the height map has {} cells, its info says {}", cm.size(),
                                            info.size()));
  std::vector<std::uint8_t> out(info.size(), 0);
  if (!config.enabled) return out;
  const int threshold = static_cast<int>(std::ceil(config.floor_margin * 100 - 1e-9));
  for (std::size_t i = 0; i < cm.size(); ++i) {
    if (cm[i] < 0 || cm[i] < threshold) continue;
    const Eigen::Vector2d p = info.centre(info.cell(static_cast<int>(i)));
    out[i] = std::none_of(solids.begin(), solids.end(), [&](const Solid& s) {
      return (s.lo - p).cwiseMax(p - s.hi).cwiseMax(0.0).norm() <= config.solid_margin;
    });
  }
  return out;
}

grid::OccupancyGrid with_seen(grid::OccupancyGrid map, const grid::GridInfo& info, const std::vector<std::int8_t>& cm,
                              const std::vector<Solid>& solids, const SeenLayerConfig& config) {
  const auto seen = seen_obstacle_cells(info, cm, solids, config);
  if (info.size() == 0) return map;
  for (int y = 0; y < map.info.height; ++y)
    for (int x = 0; x < map.info.width; ++x) {
      const auto c = info.cell_of(map.info.centre({x, y}));
      if (info.contains(c) && seen[static_cast<std::size_t>(info.index(c))]) map[{x, y}] = grid::kOccupied;
    }
  return map;
}

}  // namespace tiago::mapping
