#include "services/perception/robot_body.hpp"

#include <algorithm>

namespace tiago::perception {

namespace {
/// Where the fingers close (the manipulation service's grasp point).
constexpr const char* kGrasp = "hold_frame";  // a held jar's axis
}  // namespace

RobotBody robot_body(const robot::Kinematics& kinematics, const Eigen::VectorXd& q, double x, double y, double yaw,
                     double margin, double load_radius) {
  const auto& description = kinematics.description();
  RobotBody body;
  body.centre = {x, y};
  body.radius = description.base.footprint_radius + margin;
  const Eigen::Isometry3d base = kinematics.base_link_in_world(x, y, yaw);
  const auto links = kinematics.link_poses(q);
  for (const auto& joint : description.joints) {
    const int link = kinematics.link_index(joint.child);
    if (link < 0) continue;
    for (const auto& shape : joint.shapes) {
      BodyPart part;
      part.part_in_world = base * links[static_cast<std::size_t>(link)] * robot::from_xyz_rpy(shape.xyz, shape.rpy);
      switch (shape.kind) {
        case robot::Shape::Kind::kBox:
          part.kind = BodyPart::Kind::kBox;
          part.half = Eigen::Vector3d(shape.size[0], shape.size[1], shape.size[2]) / 2;
          break;
        case robot::Shape::Kind::kCylinder:
          part.kind = BodyPart::Kind::kCylinder;
          part.half = {shape.size[0], shape.size[0], shape.size[2] / 2};
          break;
        case robot::Shape::Kind::kSphere:
          part.kind = BodyPart::Kind::kSphere;
          part.half = Eigen::Vector3d::Constant(shape.size[0]);
          break;
      }
      part.half += Eigen::Vector3d::Constant(margin);
      body.parts.push_back(part);
    }
  }
  const bool has_hold_frame =
      std::any_of(description.frames.begin(), description.frames.end(), [](const auto& f) { return f.name == kGrasp; });
  if (load_radius > 0 && has_hold_frame) {
    BodyPart load;
    load.part_in_world = base * kinematics.pose(kGrasp, q);
    load.half = Eigen::Vector3d::Constant(load_radius);
    body.parts.push_back(load);
  }
  return body;
}

}  // namespace tiago::perception
