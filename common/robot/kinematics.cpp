#include "common/robot/kinematics.hpp"

#include <algorithm>
#include <stdexcept>

namespace tiago::robot {

Eigen::Isometry3d from_xyz_rpy(const double (&xyz)[3], const double (&rpy)[3]) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  T.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

Kinematics::Kinematics(const RobotDescription& d) : description_(d) {
  link_names_.push_back("base_link");
  for (const auto& j : d.joints) {
    Step s;
    s.parent_link = link_index(j.parent);
    link_names_.push_back(j.child);
    s.child_link = static_cast<int>(link_names_.size()) - 1;
    s.prismatic = j.type == Joint::Type::kPrismatic;
    s.q_index = -1;
    if (j.type != Joint::Type::kFixed) {
      joint_names_.push_back(j.name);
      s.q_index = static_cast<int>(joint_names_.size()) - 1;
    }
    s.origin = from_xyz_rpy(j.xyz, j.rpy);
    steps_.push_back(s);
  }
}

int Kinematics::joint_index(const std::string& name) const {
  auto it = std::find(joint_names_.begin(), joint_names_.end(), name);
  return it == joint_names_.end() ? -1 : static_cast<int>(it - joint_names_.begin());
}

int Kinematics::link_index(const std::string& name) const {
  auto it = std::find(link_names_.begin(), link_names_.end(), name);
  return it == link_names_.end() ? -1 : static_cast<int>(it - link_names_.begin());
}

bool Kinematics::carries(int ancestor, int link) const {
  // Each joint's child is the link after its parent in link_names_, so a
  // link's parent is that of the step that made it (link i, step i - 1).
  while (link > 0) {
    if (link == ancestor) return true;
    link = steps_[static_cast<std::size_t>(link - 1)].parent_link;
  }
  return link == ancestor;
}

std::vector<Eigen::Isometry3d> Kinematics::link_poses(const Eigen::VectorXd& q) const {
  if (q.size() != static_cast<Eigen::Index>(joint_names_.size()))
    throw std::invalid_argument("Kinematics: expected " + std::to_string(joint_names_.size()) + " joint positions");
  std::vector<Eigen::Isometry3d> poses(link_names_.size(), Eigen::Isometry3d::Identity());
  for (const auto& s : steps_) {
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (s.q_index >= 0) {
      const double v = q[s.q_index];
      if (s.prismatic) motion.translation().z() = v;
      else motion.linear() = Eigen::AngleAxisd(v, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
    poses[s.child_link] = poses[s.parent_link] * s.origin * motion;
  }
  return poses;
}

Eigen::Isometry3d Kinematics::pose(const std::string& name, const Eigen::VectorXd& q) const {
  const auto poses = link_poses(q);
  if (int i = link_index(name); i >= 0) return poses[i];
  for (const auto& f : description_.frames)
    if (f.name == name) return poses[link_index(f.parent)] * from_xyz_rpy(f.xyz, f.rpy);
  throw std::out_of_range("no link or frame named " + name);
}

Eigen::VectorXd Kinematics::neutral() const {
  Eigen::VectorXd q(joint_names_.size());
  for (std::size_t i = 0; i < joint_names_.size(); ++i) {
    const auto& j = description_.joint(joint_names_[i]);
    q[static_cast<Eigen::Index>(i)] = std::clamp(0.0, j.lower, j.upper);
  }
  return q;
}

Eigen::VectorXd Kinematics::with_pose(const std::string& pose, Eigen::VectorXd q) const {
  auto it = description_.poses.find(pose);
  if (it == description_.poses.end()) throw std::out_of_range("no named pose " + pose);
  for (const auto& [joint, value] : it->second) q[joint_index(joint)] = value;
  return q;
}

Eigen::VectorXd Kinematics::with_positions(const std::vector<std::string>& names, const std::vector<double>& positions,
                                           Eigen::VectorXd q) const {
  for (std::size_t i = 0; i < names.size() && i < positions.size(); ++i)
    if (const int k = joint_index(names[i]); k >= 0) q[k] = positions[i];
  return q;
}

Eigen::Isometry3d Kinematics::base_link_in_world(double x, double y, double yaw) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(x, y, description_.base.base_link_height));
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return T;
}

}  // namespace tiago::robot
