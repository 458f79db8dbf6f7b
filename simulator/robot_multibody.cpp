// Simbody file: C++17 and no NDEBUG (see object_physics.cpp).
#include "simulator/robot_multibody.hpp"

#include <Simbody.h>

#include <map>
#include <stdexcept>

namespace tiago::sim {
namespace {

SimTK::Transform from_xyz_rpy(const double (&xyz)[3], const double (&rpy)[3]) {
  // Fixed-axis X, then Y, then Z: R = Rz(yaw) Ry(pitch) Rx(roll).
  const SimTK::Rotation R = SimTK::Rotation(rpy[2], SimTK::ZAxis) * SimTK::Rotation(rpy[1], SimTK::YAxis) *
                            SimTK::Rotation(rpy[0], SimTK::XAxis);
  return SimTK::Transform(R, SimTK::Vec3(xyz[0], xyz[1], xyz[2]));
}

Eigen::Isometry3d to_eigen(const SimTK::Transform& X) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = X.R()[r][c];
    T.translation()[r] = X.p()[r];
  }
  return T;
}

}  // namespace

struct RobotMultibody::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  std::vector<SimTK::MobilizedBodyIndex> child_of_joint;
  std::vector<int> q_of_joint;  ///< index into q, or -1
  SimTK::State state;
};

RobotMultibody::RobotMultibody(const robot::RobotDescription& d) : impl_(std::make_unique<Impl>()) {
  auto& s = *impl_;
  auto body_of = [](double mass) {
    const double m = std::max(mass, 0.01);
    return SimTK::Body::Rigid(SimTK::MassProperties(m, SimTK::Vec3(0), SimTK::UnitInertia(1e-3) * m));
  };
  std::map<std::string, SimTK::MobilizedBodyIndex> link;
  SimTK::MobilizedBody::Weld base(s.matter.Ground(), SimTK::Transform(), body_of(d.base.mass), SimTK::Transform());
  link["base_link"] = base.getMobilizedBodyIndex();
  // A slider moves along its frame's x: turn x onto the joint's z and back.
  const SimTK::Rotation x_to_z(-SimTK::Pi / 2, SimTK::YAxis);
  int next_q = 0;
  for (const auto& j : d.joints) {
    const auto& parent = s.matter.getMobilizedBody(link.at(j.parent));
    const SimTK::Transform X_PF = from_xyz_rpy(j.xyz, j.rpy);
    SimTK::MobilizedBodyIndex index;
    int qi = -1;
    switch (j.type) {
      case robot::Joint::Type::kFixed:
        index = SimTK::MobilizedBody::Weld(s.matter.updMobilizedBody(parent.getMobilizedBodyIndex()), X_PF,
                                           body_of(j.mass), SimTK::Transform())
                    .getMobilizedBodyIndex();
        break;
      case robot::Joint::Type::kRevolute:
        index = SimTK::MobilizedBody::Pin(s.matter.updMobilizedBody(parent.getMobilizedBodyIndex()), X_PF,
                                          body_of(j.mass), SimTK::Transform())
                    .getMobilizedBodyIndex();
        qi = next_q++;
        break;
      case robot::Joint::Type::kPrismatic:
        index = SimTK::MobilizedBody::Slider(s.matter.updMobilizedBody(parent.getMobilizedBodyIndex()),
                                             X_PF * SimTK::Transform(x_to_z), body_of(j.mass),
                                             SimTK::Transform(x_to_z))
                    .getMobilizedBodyIndex();
        qi = next_q++;
        break;
    }
    link[j.child] = index;
    s.child_of_joint.push_back(index);
    s.q_of_joint.push_back(qi);
  }
  s.system.realizeTopology();
  s.state = s.system.getDefaultState();
}

RobotMultibody::~RobotMultibody() = default;

std::vector<Eigen::Isometry3d> RobotMultibody::child_link_poses(const Eigen::VectorXd& q) const {
  auto& s = *impl_;
  SimTK::State state = s.state;
  for (std::size_t i = 0; i < s.child_of_joint.size(); ++i) {
    if (s.q_of_joint[i] < 0) continue;
    if (s.q_of_joint[i] >= q.size()) throw std::invalid_argument("RobotMultibody: too few joint positions");
    s.matter.getMobilizedBody(s.child_of_joint[i]).setOneQ(state, 0, q[s.q_of_joint[i]]);
  }
  s.system.realize(state, SimTK::Stage::Position);
  std::vector<Eigen::Isometry3d> out;
  for (auto index : s.child_of_joint) out.push_back(to_eigen(s.matter.getMobilizedBody(index).getBodyTransform(state)));
  return out;
}

}  // namespace tiago::sim
