#include "services/bt/place_spots.hpp"

#include <algorithm>
#include <cmath>

namespace tiago::bt {

std::vector<Eigen::Vector2d> free_spots(const places::Surface& s, const std::vector<SurfaceObstacle>& obstacles,
                                        const Eigen::Vector2d& robot, const SpotConfig& c) {
  std::vector<std::pair<double, Eigen::Vector2d>> free;
  const Eigen::Vector2d lo = s.lo() + Eigen::Vector2d::Constant(c.inset), hi = s.hi() - Eigen::Vector2d::Constant(c.inset);
  if ((hi.array() < lo.array()).any()) return {};
  const int nx = static_cast<int>(std::floor((hi.x() - lo.x()) / c.step + 1e-9)) + 1;
  const int ny = static_cast<int>(std::floor((hi.y() - lo.y()) / c.step + 1e-9)) + 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d p = lo + c.step * Eigen::Vector2d(i, j);
      const bool clear = std::all_of(obstacles.begin(), obstacles.end(), [&](const SurfaceObstacle& o) {
        return (p - o.at).norm() >= o.radius + c.jar_radius + c.clearance;
      });
      if (clear) free.emplace_back((p - robot).norm(), p);
    }
  std::stable_sort(free.begin(), free.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Eigen::Vector2d> out;
  for (const auto& [d, p] : free) {
    if (static_cast<int>(out.size()) >= c.max_spots) break;
    if (std::all_of(out.begin(), out.end(), [&](const Eigen::Vector2d& q) { return (p - q).norm() >= c.spread; }))
      out.push_back(p);
  }
  return out;
}

}  // namespace tiago::bt
