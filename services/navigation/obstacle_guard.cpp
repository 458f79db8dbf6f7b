#include "services/navigation/obstacle_guard.hpp"

#include <algorithm>
#include <cmath>

namespace tiago::navigation {

std::optional<InTheWay> first_in_the_way(const std::vector<Eigen::Vector2d>& points, const GuardConfig& c,
                                         double curvature, double horizon) {
  const double r = c.footprint_radius + c.stop_margin;
  if (std::abs(curvature) < 1e-6) {
    // The disc moving along +x meets p once x reaches p.x - sqrt(r^2 - p.y^2).
    std::optional<InTheWay> best;
    for (const auto& p : points) {
      if (std::abs(p.y()) >= r || p.x() < 0) continue;
      const double d = std::max(0.0, p.x() - std::sqrt(r * r - p.y() * p.y()));
      if (!best || d < best->distance) best = InTheWay{d, p};
    }
    if (best && best->distance <= horizon) return best;
    return std::nullopt;
  }
  // On an arc: march the disc along it. Only points it can reach count,
  // and only while it moves towards them: a point behind the centre that
  // the footprint already overlaps (the base backed against a plinth) is
  // left behind, as on a straight line, not a block for good.
  std::vector<Eigen::Vector2d> near;
  for (const auto& p : points)
    if (p.norm() < horizon + r) near.push_back(p);
  constexpr double kStep = 0.01;  // m
  const double turn_limit = 2 * M_PI / std::abs(curvature);  // a full circle at most
  for (double s = 0; s <= std::min(horizon, turn_limit); s += kStep) {
    const Eigen::Vector2d at(std::sin(curvature * s) / curvature, (1 - std::cos(curvature * s)) / curvature);
    const Eigen::Vector2d heading(std::cos(curvature * s), std::sin(curvature * s));
    for (const auto& p : near)
      if ((p - at).squaredNorm() < r * r && (p - at).dot(heading) >= 0) return InTheWay{std::max(0.0, s - kStep), p};
  }
  return std::nullopt;
}

double clearance_ahead(const std::vector<Eigen::Vector2d>& points, const GuardConfig& c, double curvature,
                       double horizon) {
  const auto first = first_in_the_way(points, c, curvature, horizon);
  return first ? first->distance : INFINITY;
}

double safe_speed(const std::vector<Eigen::Vector2d>& points, double remaining, const GuardConfig& c,
                  double curvature) {
  const double clear = clearance_ahead(points, c, curvature);
  if (clear >= remaining) return INFINITY;
  return std::sqrt(2 * c.deceleration * std::max(0.0, clear - 0.01));
}

std::vector<Eigen::Vector2d> in_base_frame(const std::vector<Eigen::Vector2d>& points, const Pose2& pose) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  std::vector<Eigen::Vector2d> out;
  out.reserve(points.size());
  for (const auto& p : points) {
    const Eigen::Vector2d d = p - Eigen::Vector2d(pose.x, pose.y);
    out.emplace_back(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  }
  return out;
}

Eigen::Vector2d scanner_at(const Pose2& pose, const Eigen::Vector2d& lidar_in_base) {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  return {pose.x + c * lidar_in_base.x() - s * lidar_in_base.y(),
          pose.y + s * lidar_in_base.x() + c * lidar_in_base.y()};
}

std::vector<Eigen::Vector2d> scan_points(const mapping::Scan& scan, const Pose2& pose,
                                         const Eigen::Vector2d& lidar_in_base) {
  const Eigen::Vector2d origin = scanner_at(pose, lidar_in_base);
  std::vector<Eigen::Vector2d> points;
  points.reserve(scan.ranges.size());
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double d = scan.ranges[i];
    if (!std::isfinite(d) || d < scan.range_min || d >= scan.range_max) continue;
    const double a = pose.yaw + scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    points.push_back(origin + d * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return points;
}

void SweepMemory::moved(double v, double omega, double dt) {
  const double mid = odometry_.yaw + omega * dt / 2;
  odometry_.x += v * std::cos(mid) * dt;
  odometry_.y += v * std::sin(mid) * dt;
  odometry_.yaw = std::remainder(odometry_.yaw + omega * dt, 2 * M_PI);
}

const std::vector<Eigen::Vector2d>& SweepMemory::update(const mapping::Scan& scan, const Pose2& pose) {
  const Eigen::Vector2d scanner = scanner_at(odometry_, lidar_in_base_);
  std::vector<Eigen::Vector2d> kept;
  for (const auto* earlier : {&returns_odometry_, &remembered_})
    for (const auto& p : *earlier)
      if ((p - scanner).norm() < scan.range_min) kept.push_back(p);
  remembered_ = std::move(kept);
  returns_odometry_ = scan_points(scan, odometry_, lidar_in_base_);
  returns_ = scan_points(scan, pose, lidar_in_base_);
  return returns_;
}

std::vector<Eigen::Vector2d> SweepMemory::remembered(const Pose2& pose) const {
  const double c = std::cos(pose.yaw), s = std::sin(pose.yaw);
  std::vector<Eigen::Vector2d> world;
  world.reserve(remembered_.size());
  for (const auto& b : in_base_frame(remembered_, odometry_))
    world.emplace_back(pose.x + c * b.x() - s * b.y(), pose.y + s * b.x() + c * b.y());
  return world;
}

std::optional<PathBlock> path_blocked_at(const std::vector<Eigen::Vector2d>& path, double from, double horizon,
                                         const std::vector<Eigen::Vector2d>& points, double radius) {
  double s0 = 0;  // path length at the segment's start
  const double until = from + horizon;
  for (std::size_t i = 0; i + 1 < path.size() && s0 < until; ++i) {
    const Eigen::Vector2d ab = path[i + 1] - path[i];
    const double len = ab.norm();
    const double lo = std::max(from, s0), hi = std::min(until, s0 + len);
    if (len > 0 && hi >= lo) {
      // The stretch [lo, hi] of this segment: the first of its points (in
      // order along it) that comes within `radius` of an obstacle.
      const Eigen::Vector2d dir = ab / len;
      const Eigen::Vector2d a = path[i] + (lo - s0) * dir;
      std::optional<PathBlock> first;
      for (const auto& p : points) {
        const double u = std::clamp((p - a).dot(dir), 0.0, hi - lo);
        const double off = (a + u * dir - p).norm();
        if (off >= radius) continue;
        // Back along the segment to where the disc first touches p.
        const double perp = std::abs((p - a).x() * dir.y() - (p - a).y() * dir.x());
        const double at = std::max(0.0, (p - a).dot(dir) - std::sqrt(std::max(0.0, radius * radius - perp * perp)));
        if (!first || std::min(at, hi - lo) < first->along) first = PathBlock{std::min(at, hi - lo), p};
      }
      if (first) return PathBlock{lo - from + first->along, first->point};
    }
    s0 += len;
  }
  return std::nullopt;
}

}  // namespace tiago::navigation
