#pragma once
/// @file
/// Evaluation only (ground truth): where the jars ended and whether the
/// mission succeeded: each jar on the placement surface (the kitchen
/// table's top), upright (tilt under 10 degrees), not touching another.

#include "common/robot/robot_description.hpp"
#include "simulator/world.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace tiago::eval {

struct ObjectPose {
  std::string name;
  Eigen::Isometry3d pose;  ///< world; a jar's is the centre of its base
};

struct JarVerdict {
  std::string name;
  Eigen::Vector3d position{0, 0, 0};  ///< base centre, world
  double tilt_deg{0};                 ///< of its axis from vertical
  bool on_surface{false};             ///< its base centre over the surface's top, at its height
  bool upright{false};                ///< tilt under 10 degrees
  bool apart{false};                  ///< further than two radii from every other jar
  bool placed() const { return on_surface && upright && apart; }
};

struct MissionVerdict {
  std::vector<JarVerdict> jars;
  int placed{0};
  bool success{false};  ///< every jar placed
};

/// @throws std::invalid_argument if a jar of the world has no pose.
MissionVerdict judge(const sim::World& world, const std::vector<ObjectPose>& objects);

/// The least time in which the joints could have gone from `before` to
/// `after` (positions of the joints `names`, rad or m): the slowest joint at
/// its speed limit. Joints the robot has no speed limit for are left out.
/// Summed over a run's joint states, a lower bound for its arm motions.
double least_joint_motion_time(const robot::RobotDescription& robot, const std::vector<std::string>& names,
                               const std::vector<double>& before, const std::vector<double>& after);

}  // namespace tiago::eval
