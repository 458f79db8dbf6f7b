#pragma once
/// @file
/// Where a jar can go on a surface: spots on a grid over the surface's top,
/// inside its edges, clear of everything seen standing on it (detected
/// objects, jars placed before) by a margin, nearest the robot first.
/// Knows nothing of DDS.

#include "common/places/places.hpp"

#include <Eigen/Core>

#include <vector>

namespace tiago::bt {

struct SpotConfig {
  double inset{0.10};      ///< m between a spot and the surface's edges
  double step{0.05};       ///< m between candidate spots
  double clearance{0.06};  ///< m kept between a placed jar's outline and an obstacle's
  double jar_radius{0.045};  ///< m
  int max_spots{24};       ///< spots returned
  double spread{0.15};     ///< m between the spots returned, so that they reach round the table
};

/// Something standing on the surface, as a circle of the floor plan.
struct SurfaceObstacle {
  Eigen::Vector2d at{0, 0};
  double radius{0.05};
};

/// Up to max_spots free spots on `surface`, nearest `robot` first (ties: the
/// grid's order), each `spread` from those before it.
std::vector<Eigen::Vector2d> free_spots(const places::Surface& surface, const std::vector<SurfaceObstacle>& obstacles,
                                        const Eigen::Vector2d& robot, const SpotConfig& config = {});

}  // namespace tiago::bt
