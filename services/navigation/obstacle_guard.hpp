#pragma once
/// @file
/// The reactive layer's first duty: never drive into something. Looks at
/// one lidar sweep for points in the strip the robot's footprint will sweep
/// over while it brakes, ahead of it (or behind, where the lidar is blind:
/// backing up is only allowed a short way). Knows nothing of DDS.

#include "services/mapping/occupancy_mapper.hpp"

#include <Eigen/Core>

namespace tiago::navigation {

struct GuardConfig {
  double footprint_radius{0.265};      ///< m
  double stop_margin{0.02};            ///< m kept between the footprint and an obstacle
  double deceleration{0.39};           ///< m/s^2 the base can brake at (80 % of 5 rad/s^2 x 0.0985 m)
  Eigen::Vector2d lidar_in_base{0.202, 0};  ///< m, the lidar's position in the base frame (facing forward)
};

/// Distance (m) the robot can still drive straight ahead before its
/// footprint comes within `stop_margin` of a lidar point; infinity if none
/// is in its way within range.
double clearance_ahead(const mapping::Scan& scan, const GuardConfig& c);

/// The fastest forward speed (m/s) from which the robot can still stop
/// with its margin kept, for a robot that means to drive `remaining` m
/// more: infinite when nothing lies ahead within that distance (an
/// obstacle beyond the goal is not in the way), 0 when it must not move on.
double safe_speed(const mapping::Scan& scan, double remaining, const GuardConfig& c);

}  // namespace tiago::navigation
