#pragma once
/// @file
/// Forward kinematics of a RobotDescription on Eigen: the pose of every
/// link and frame in base_link for given joint positions. The simulator's
/// Simbody model is built from the same description (and tested against
/// this), and the IK of the manipulation service uses it.

#include "common/robot/robot_description.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace tiago::robot {

/// xyz then roll-pitch-yaw about fixed X, Y, Z (URDF's convention).
Eigen::Isometry3d from_xyz_rpy(const double (&xyz)[3], const double (&rpy)[3]);

class Kinematics {
 public:
  explicit Kinematics(const RobotDescription& description);

  /// The moving joints, in the order of a position vector q.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  /// Index of a moving joint in q, or -1.
  int joint_index(const std::string& name) const;
  /// Links, base_link first; index into link_poses().
  const std::vector<std::string>& link_names() const { return link_names_; }
  int link_index(const std::string& name) const;
  /// Whether link `link` hangs from link `ancestor` (or is it): whether a
  /// joint that moves `ancestor` carries `link` along.
  bool carries(int ancestor, int link) const;

  /// Every link's pose in base_link.
  /// @throws std::invalid_argument if q has the wrong size.
  std::vector<Eigen::Isometry3d> link_poses(const Eigen::VectorXd& q) const;
  /// A link's or a frame's pose in base_link.
  /// @throws std::out_of_range for an unknown name.
  Eigen::Isometry3d pose(const std::string& link_or_frame, const Eigen::VectorXd& q) const;

  /// Joint positions with every joint at 0 clamped into its limits.
  Eigen::VectorXd neutral() const;
  /// `start` with the joints of a named pose set.
  /// @throws std::out_of_range for an unknown pose.
  Eigen::VectorXd with_pose(const std::string& pose, Eigen::VectorXd start) const;
  /// `start` with the named joints set (a joint_states message, say);
  /// unknown names are skipped.
  Eigen::VectorXd with_positions(const std::vector<std::string>& names, const std::vector<double>& positions,
                                 Eigen::VectorXd start) const;

  /// base_link in the world for a base at (x, y) heading `yaw` on the floor.
  Eigen::Isometry3d base_link_in_world(double x, double y, double yaw) const;

  const RobotDescription& description() const { return description_; }

 private:
  struct Step {
    int parent_link;
    int child_link;
    int q_index;  ///< -1 for fixed joints
    bool prismatic;
    Eigen::Isometry3d origin;
  };
  RobotDescription description_;
  std::vector<std::string> joint_names_;
  std::vector<std::string> link_names_;
  std::vector<Step> steps_;
};

}  // namespace tiago::robot
