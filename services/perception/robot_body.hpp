#pragma once
/// @file
/// The robot as its head camera sees it, from the robot description: the
/// base's footprint, and every link's shapes and the gripper's load placed
/// with the joints of a tick, each grown by a margin, for the height map
/// to leave out. Knows nothing of DDS.

#include "common/robot/kinematics.hpp"
#include "services/perception/height_map.hpp"

namespace tiago::perception {

/// The body of a robot whose base is at (x, y) heading `yaw` (world, m,
/// rad) with joint positions `q`: the footprint's radius and every link's
/// shapes grown by `margin` m, and a sphere of `load_radius` m about the
/// hold frame (a jar in the gripper, whose axis is there; none if 0 or the
/// description has no hold_frame).
/// @throws std::invalid_argument if q has the wrong size.
RobotBody robot_body(const robot::Kinematics& kinematics, const Eigen::VectorXd& q, double x, double y, double yaw,
                     double margin, double load_radius);

}  // namespace tiago::perception
