#include "services/bt/sight.hpp"

namespace tiago::bt {

bool hidden(const Eigen::Vector2d& eye, const Eigen::Vector2d& spot, const std::vector<SightBlocker>& blockers,
            double jar_radius) {
  const Eigen::Vector2d ray = spot - eye;
  const double len2 = ray.squaredNorm();
  if (len2 <= 0) return false;
  for (const auto& b : blockers) {
    if ((b.centre - spot).norm() < b.radius + jar_radius) continue;
    const double u = (b.centre - eye).dot(ray) / len2;
    if (u <= 0 || u >= 1) continue;  // behind the eye, or beyond the spot
    if ((eye + u * ray - b.centre).norm() < b.radius + jar_radius) return true;
  }
  return false;
}

}  // namespace tiago::bt
