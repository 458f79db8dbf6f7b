#include "services/navigation/obstacle_guard.hpp"

#include <cmath>

namespace tiago::navigation {

double clearance_ahead(const mapping::Scan& scan, const GuardConfig& c) {
  double best = INFINITY;
  const double r = c.footprint_radius + c.stop_margin;
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double d = scan.ranges[i];
    if (!std::isfinite(d) || d < scan.range_min || d >= scan.range_max) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const Eigen::Vector2d p = c.lidar_in_base + d * Eigen::Vector2d(std::cos(a), std::sin(a));
    // The disc of radius r moving along +x meets p once x reaches
    // p.x - sqrt(r^2 - p.y^2), if |p.y| < r.
    if (std::abs(p.y()) >= r || p.x() < 0) continue;
    best = std::min(best, std::max(0.0, p.x() - std::sqrt(r * r - p.y() * p.y())));
  }
  return best;
}

double safe_speed(const mapping::Scan& scan, double remaining, const GuardConfig& c) {
  const double clear = clearance_ahead(scan, c);
  if (clear >= remaining) return INFINITY;
  return std::sqrt(2 * c.deceleration * std::max(0.0, clear - 0.01));
}

}  // namespace tiago::navigation
