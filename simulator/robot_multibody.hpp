#pragma once
/// @file
/// The robot description as a Simbody multibody tree (pins for revolute
/// joints, sliders for prismatic ones, welds for fixed ones, base_link on
/// Ground). Today it checks the forward kinematics the services use
/// against Simbody's own; it is where the arm's dynamics will live.

#include "common/robot/robot_description.hpp"

#include <Eigen/Geometry>

#include <memory>
#include <vector>

namespace tiago::sim {

class RobotMultibody {
 public:
  explicit RobotMultibody(const robot::RobotDescription& description);
  ~RobotMultibody();
  RobotMultibody(const RobotMultibody&) = delete;
  RobotMultibody& operator=(const RobotMultibody&) = delete;

  /// Poses in base_link of the child link of every joint, in the
  /// description's joint order, for joint positions `q` (moving joints in
  /// file order, as robot::Kinematics orders them).
  std::vector<Eigen::Isometry3d> child_link_poses(const Eigen::VectorXd& q) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tiago::sim
