#pragma once
/// @file
/// Whether the camera can see a spot on a worktop from where the robot
/// stands, in the floor plan: things detected on the worktops (a cereal
/// box, another jar) hide what stands behind them. Knows nothing of DDS.

#include <Eigen/Core>

#include <vector>

namespace tiago::bt {

/// Something the camera cannot see through, seen from above.
struct SightBlocker {
  Eigen::Vector2d centre{0, 0};  ///< world x, y, m
  double radius{0};              ///< m
};

/// Whether a jar of `jar_radius` at `spot` is hidden from `eye` (world
/// x, y, m): some blocker's disc comes within jar_radius of the straight
/// line between them. A blocker whose disc overlaps the jar's at the spot
/// is where a jar at the spot would stand, not in front of it; one just
/// clear of it hides the spot like any other.
bool hidden(const Eigen::Vector2d& eye, const Eigen::Vector2d& spot, const std::vector<SightBlocker>& blockers,
            double jar_radius);

}  // namespace tiago::bt
