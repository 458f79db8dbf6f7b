#include "tests/eval/mission_eval.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tiago::eval {

MissionVerdict judge(const sim::World& world, const std::vector<ObjectPose>& objects) {
  const auto& surface = world.fixture(world.placement_surface);
  const Eigen::Vector3d half = surface.size / 2;
  const double top = surface.pose.translation().z() + half.z();
  MissionVerdict v;
  for (const auto& jar : world.jars) {
    const auto it = std::find_if(objects.begin(), objects.end(), [&](const ObjectPose& o) { return o.name == jar.name; });
    if (it == objects.end()) throw std::invalid_argument("judge: no pose for " + jar.name);
    JarVerdict j;
    j.name = jar.name;
    j.position = it->pose.translation();
    const double up = std::clamp(it->pose.linear().col(2).z(), -1.0, 1.0);
    j.tilt_deg = std::acos(up) * 180 / M_PI;
    const Eigen::Vector3d local = surface.pose.inverse() * j.position;
    j.on_surface = std::abs(local.x()) <= half.x() && std::abs(local.y()) <= half.y() &&
                   std::abs(j.position.z() - top) < 0.01;
    j.upright = j.tilt_deg < 10;
    j.apart = true;
    for (const auto& other : world.jars) {
      if (other.name == jar.name) continue;
      const auto o = std::find_if(objects.begin(), objects.end(), [&](const ObjectPose& p) { return p.name == other.name; });
      if (o != objects.end() &&
          (o->pose.translation() - j.position).head<2>().norm() <= jar.radius + other.radius + 0.005)
        j.apart = false;
    }
    v.placed += j.placed() ? 1 : 0;
    v.jars.push_back(j);
  }
  v.success = v.placed == static_cast<int>(world.jars.size());
  return v;
}

double least_joint_motion_time(const robot::RobotDescription& robot, const std::vector<std::string>& names,
                               const std::vector<double>& before, const std::vector<double>& after) {
  double t = 0;
  for (std::size_t i = 0; i < names.size() && i < before.size() && i < after.size(); ++i) {
    const auto joint = std::find_if(robot.joints.begin(), robot.joints.end(),
                                    [&](const robot::Joint& j) { return j.name == names[i]; });
    if (joint == robot.joints.end() || joint->velocity <= 0) continue;
    t = std::max(t, std::abs(after[i] - before[i]) / joint->velocity);
  }
  return t;
}

}  // namespace tiago::eval
