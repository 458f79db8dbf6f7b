#include "services/perception/height_map.hpp"

#include <Eigen/Geometry>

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

bool BodyPart::contains(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d p = part_in_world.inverse() * world;
  switch (kind) {
    case Kind::kBox:
      return (p.cwiseAbs() - half).maxCoeff() <= 0;
    case Kind::kCylinder:
      return p.head<2>().norm() <= half.x() && std::abs(p.z()) <= half.z();
    case Kind::kSphere:
      return p.norm() <= half.x();
  }
  return false;
}

double BodyPart::bounding_radius() const {
  switch (kind) {
    case Kind::kBox:
      return half.norm();
    case Kind::kCylinder:
      return std::hypot(half.x(), half.z());
    case Kind::kSphere:
      return half.x();
  }
  return 0;
}

namespace {

/// The parts' bounding spheres, and the box that holds them all: most
/// points of a frame are nowhere near the arm, and one box test sends
/// them on.
struct PartsFilter {
  explicit PartsFilter(const std::vector<BodyPart>& parts) : parts_(parts) {
    for (const auto& part : parts) {
      const double r = part.bounding_radius();
      const Eigen::Vector3d c = part.part_in_world.translation();
      spheres_.emplace_back(c, r * r);
      bounds_.extend(c - Eigen::Vector3d::Constant(r));
      bounds_.extend(c + Eigen::Vector3d::Constant(r));
    }
  }
  bool contains(const Eigen::Vector3d& p) const {
    if (!bounds_.contains(p)) return false;
    for (std::size_t i = 0; i < parts_.size(); ++i)
      if ((p - spheres_[i].first).squaredNorm() <= spheres_[i].second && parts_[i].contains(p)) return true;
    return false;
  }

 private:
  const std::vector<BodyPart>& parts_;
  std::vector<std::pair<Eigen::Vector3d, double>> spheres_;  ///< centre, squared radius
  Eigen::AlignedBox3d bounds_;                               ///< empty without parts
};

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

FrameUpdate HeightMap::integrate(const float* depth, const CameraModel& camera, const RobotBody& body,
                                 const std::vector<Column>& objects) {
  FrameUpdate update;
  scratch_.clear();
  const double body_r2 = body.radius * body.radius;
  const PartsFilter parts(body.parts);
  for (int v = config_.stride / 2; v < camera.height; v += config_.stride) {
    for (int u = config_.stride / 2; u < camera.width; u += config_.stride) {
      const double d = depth[v * camera.width + u];
      // 0 is "no return" whatever min_range says; NaN fails every comparison.
      if (!(d > 0 && d >= config_.min_range && d <= config_.max_range)) continue;
      const Eigen::Vector3d p = camera.point(u, v, d);
      if (p.z() > config_.ceiling) continue;
      if ((p.head<2>() - body.centre).squaredNorm() < body_r2 || parts.contains(p)) continue;
      if (std::any_of(objects.begin(), objects.end(), [&](const Column& o) {
            return p.z() < o.top && (p.head<2>() - o.centre).squaredNorm() < o.radius * o.radius;
          }))
        continue;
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
