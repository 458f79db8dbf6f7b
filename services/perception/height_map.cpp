#include "services/perception/height_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tiago::perception {

HeightMap::HeightMap(const HeightMapConfig& config) : config_(config) {
  if (config.min.size() != 2 || config.max.size() != 2)
    throw std::invalid_argument("height map: min and max are two numbers each (x, y)");
  if (!(config.min_range < config.max_range))
    throw std::invalid_argument("height map: min_range must be below max_range");
  if (config.stride < 1 || config.min_points < 1)
    throw std::invalid_argument("height map: stride and min_points must be at least 1");
  info_ = grid::covering({config.min[0], config.min[1]}, {config.max[0], config.max[1]}, config.resolution);
  heights_.assign(info_.size(), std::numeric_limits<float>::quiet_NaN());
}

namespace {

/// Whether the frame looked through `p` (world): the pixel that p falls on
/// has a valid depth beyond p's by more than `tolerance` m, so nothing is
/// at p any more. False if p is out of the picture, hidden behind
/// something nearer, on a surface still there or on a pixel with no return.
/// `world_in_camera`: camera.camera_in_world's inverse.
bool looked_through(const Eigen::Vector3d& p, const float* depth, const CameraModel& camera,
                    const Eigen::Isometry3d& world_in_camera, double tolerance) {
  const Eigen::Vector3d c = world_in_camera * p;
  if (!(c.x() > 0)) return false;
  // CameraModel::point inverted: image right is -y, image down -z.
  const long u = std::lround(camera.cx - camera.fx * c.y() / c.x());
  const long v = std::lround(camera.cy - camera.fy * c.z() / c.x());
  if (u < 0 || v < 0 || u >= camera.width || v >= camera.height) return false;
  const double d = depth[v * camera.width + u];
  return std::isfinite(d) && d > 0 && d > c.x() + tolerance;
}

}  // namespace

FrameUpdate HeightMap::integrate(const float* depth, const CameraModel& camera, const RobotBody& body) {
  FrameUpdate update;
  scratch_.clear();
  const double body_r2 = body.radius * body.radius;
  for (int v = config_.stride / 2; v < camera.height; v += config_.stride) {
    for (int u = config_.stride / 2; u < camera.width; u += config_.stride) {
      const double d = depth[v * camera.width + u];
      // 0 is "no return" whatever min_range says; NaN fails every comparison.
      if (!(d > 0 && d >= config_.min_range && d <= config_.max_range)) continue;
      const Eigen::Vector3d p = camera.point(u, v, d);
      if ((p.head<2>() - body.centre).squaredNorm() < body_r2) continue;
      const grid::Cell c = info_.cell_of(p.head<2>());
      if (!info_.contains(c)) continue;
      scratch_.emplace_back(info_.index(c), static_cast<float>(p.z()));
    }
  }
  update.points = static_cast<int>(scratch_.size());
  // Sorted by cell, highest first within a cell (ties by height only, so
  // the result does not depend on the pixel order).
  std::sort(scratch_.begin(), scratch_.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first < b.first : a.second > b.second; });
  const std::size_t k = static_cast<std::size_t>(config_.min_points);
  const Eigen::Isometry3d world_in_camera = camera.camera_in_world.inverse();
  for (std::size_t i = 0; i < scratch_.size();) {
    std::size_t end = i;
    while (end < scratch_.size() && scratch_[end].first == scratch_[i].first) ++end;
    // The k-th highest: one stray point (a depth outlier, a speck) can
    // neither raise a cell nor make an unseen cell seen.
    if (end - i >= k) {
      float& h = heights_[static_cast<std::size_t>(scratch_[i].first)];
      const float seen = scratch_[i + k - 1].second;
      // Down only where the frame looked through the old top: a frame whose
      // edge cuts a table off but shows the floor under it (or whose stride
      // missed the top) must not lower the table.
      const auto centre = info_.centre(info_.cell(scratch_[i].first));
      if (std::isnan(h) || seen >= h ||
          looked_through({centre.x(), centre.y(), h}, depth, camera, world_in_camera, 2 * info_.resolution))
        h = seen;
      ++update.cells;
    }
    i = end;
  }
  return update;
}

std::optional<double> HeightMap::height(grid::Cell c) const {
  if (!info_.contains(c)) return std::nullopt;
  const float h = heights_[static_cast<std::size_t>(info_.index(c))];
  if (std::isnan(h)) return std::nullopt;
  return h;
}

grid::OccupancyGrid HeightMap::centimetres() const {
  grid::OccupancyGrid g(info_, grid::kUnknown);
  for (std::size_t i = 0; i < heights_.size(); ++i)
    if (!std::isnan(heights_[i]))
      g.data[i] = static_cast<std::int8_t>(std::clamp(std::lround(100.0 * heights_[i]), 0L, 127L));
  return g;
}

}  // namespace tiago::perception
