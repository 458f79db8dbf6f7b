#include "tests/eval/mission_eval.hpp"

#include "common/robot/kinematics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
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

void MotionWatch::add(const std::vector<ObjectPose>& objects, const std::string& held) {
  for (const auto& o : objects) {
    auto it = std::find_if(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.name == o.name; });
    if (it == tracks_.end()) {
      tracks_.push_back({o.name, std::nullopt, false, {o.name, 0, 0}});
      it = tracks_.end() - 1;
    }
    if (o.name == held) {
      it->carried = true;
      it->reference.reset();
      continue;
    }
    // Let go (or the first sample): where it stands now is where it must stay.
    if (!it->reference) {
      it->reference = o.pose;
      continue;
    }
    const double moved = (o.pose.translation() - it->reference->translation()).norm();
    const double up = std::clamp(o.pose.linear().col(2).dot(it->reference->linear().col(2)), -1.0, 1.0);
    it->worst.moved_m = std::max(it->worst.moved_m, moved);
    it->worst.tilt_deg = std::max(it->worst.tilt_deg, std::acos(up) * 180 / M_PI);
  }
}

std::vector<MotionWatch::Moved> MotionWatch::moved(double max_move_m, double max_tilt_deg) const {
  std::vector<Moved> out;
  for (const auto& t : tracks_)
    if (t.worst.moved_m > max_move_m || t.worst.tilt_deg > max_tilt_deg) out.push_back(t.worst);
  return out;
}

bool MotionWatch::carried(const std::string& name) const {
  return std::any_of(tracks_.begin(), tracks_.end(), [&](const Track& t) { return t.name == name && t.carried; });
}

std::vector<Failure> failures(const MissionVerdict& verdict, const sim::World& world, unsigned contacts,
                              const std::vector<ContactRecord>& reported, const std::vector<MotionWatch::Moved>& moved,
                              bool time_limit_passed, double time_limit_s) {
  std::vector<Failure> out;
  const auto& surface = world.fixture(world.placement_surface);
  for (const auto& j : verdict.jars) {
    if (j.placed()) continue;
    std::string where;
    if (!j.on_surface) {
      // Which fixture's top it stands on, if any, else the floor or mid-air.
      std::string on = j.position.z() < 0.02 ? "the floor" : "";
      for (const auto& f : world.fixtures) {
        if (!on.empty()) break;
        const Eigen::Vector3d local = f.pose.inverse() * j.position;
        if (std::abs(local.x()) <= f.size.x() / 2 && std::abs(local.y()) <= f.size.y() / 2 &&
            std::abs(local.z() - f.size.z() / 2) < 0.02)
          on = f.name;
      }
      where = fmt::format("not on {}: on {} at ({:.2f}, {:.2f}, {:.2f})", surface.name, on.empty() ? "nothing" : on,
                          j.position.x(), j.position.y(), j.position.z());
    } else if (!j.upright) {
      where = fmt::format("on {} but tilted {:.0f} degrees", surface.name, j.tilt_deg);
    } else {
      where = fmt::format("on {} but touching another jar", surface.name);
    }
    out.push_back({"jar_not_placed", j.name + " " + where});
  }
  std::vector<ContactRecord> made, struck;
  for (const auto& c : reported)
    (c.robot_still && pushing(world, c.other, c.time_s) ? struck : made).push_back(c);
  auto listed = [](std::string detail, const std::vector<ContactRecord>& cs, const char* verb) {
    for (std::size_t i = 0; i < cs.size() && i < 3; ++i)
      detail += fmt::format("{}{} {} {} at t = {:.1f} s", i == 0 ? ": " : "; ", cs[i].robot_part, verb, cs[i].other,
                            cs[i].time_s);
    if (cs.size() > 3) detail += "; ...";
    return detail;
  };
  // The simulator's count holds the contacts whose details were lost too: the robot's, for all we know.
  const std::size_t by_robot = std::max<std::size_t>(contacts, reported.size()) - struck.size();
  if (by_robot > 0) out.push_back({"contact", listed(fmt::format("{} contact(s)", by_robot), made, "touched")});
  if (!struck.empty())
    out.push_back({"struck_while_still",
                   listed(fmt::format("{} contact(s) a pushed chair made with the robot standing still", struck.size()),
                          struck, "was struck by")});
  for (const auto& m : moved)
    out.push_back({"object_moved", fmt::format("{} moved {:.3f} m and tipped {:.1f} degrees while not carried", m.name,
                                               m.moved_m, m.tilt_deg)});
  if (time_limit_passed)
    out.push_back({"time_limit", fmt::format("the time limit of {:.0f} s of simulated time passed", time_limit_s)});
  return out;
}

void StillWatch::add_base(double t, const Eigen::Vector3d& pose) { base_.emplace_back(t, pose); }

void StillWatch::add_joints(double t, const std::vector<double>& positions) { joints_.emplace_back(t, positions); }

bool StillWatch::still(double t, double window, double tolerance_m, double tolerance_rad) const {
  // From the last sample at or before the window's start to the last at or before t.
  auto span = [&](const auto& samples) {
    auto end = std::upper_bound(samples.begin(), samples.end(), t,
                                [](double v, const auto& s) { return v < s.first; });
    auto begin = std::upper_bound(samples.begin(), end, t - window,
                                  [](double v, const auto& s) { return v < s.first; });
    if (begin == samples.begin()) return std::pair{end, end};  // nothing before the window
    return std::pair{std::prev(begin), end};
  };
  const auto [b0, b1] = span(base_);
  const auto [j0, j1] = span(joints_);
  if (b0 == b1 || j0 == j1) return false;
  for (auto it = b0; it != b1; ++it) {
    const Eigen::Vector3d d = it->second - b0->second;
    if (d.head<2>().norm() >= tolerance_m || std::abs(std::remainder(d.z(), 2 * M_PI)) >= tolerance_rad) return false;
  }
  for (auto it = j0; it != j1; ++it) {
    if (it->second.size() != j0->second.size()) return false;
    for (std::size_t k = 0; k < it->second.size(); ++k)
      if (std::abs(it->second[k] - j0->second[k]) >= tolerance_rad) return false;
  }
  return true;
}

const sim::Motion* pushing(const sim::World& world, const std::string& other, double t, double linger) {
  for (const auto& m : world.motions) {
    if (other.rfind(m.object + "_", 0) != 0) continue;
    double length = 0;
    for (std::size_t i = 1; i < m.path.size(); ++i) length += (m.path[i] - m.path[i - 1]).norm();
    if (t >= m.start_s && t <= m.start_s + length / m.speed_mps + linger) return &m;
  }
  return nullptr;
}

double horizontal_reach(const robot::RobotDescription& robot) {
  const robot::Kinematics k(robot);
  const auto& names = k.joint_names();
  std::mt19937 rng(7);
  double reach = 0;
  Eigen::VectorXd q(static_cast<Eigen::Index>(names.size()));
  for (int s = 0; s < 4000; ++s) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      const auto& j = robot.joint(names[i]);
      q[static_cast<Eigen::Index>(i)] = j.lower + (j.upper - j.lower) * (rng() / double(std::mt19937::max()));
    }
    reach = std::max(reach, k.pose("grasp_frame", q).translation().head<2>().norm());
  }
  return reach + 0.05;
}

double lower_bound_before_run(const sim::World& world, const robot::RobotDescription& robot) {
  const double reach = horizontal_reach(robot);
  const double speed = robot.base.max_wheel_speed * robot.base.wheel_radius;
  const auto& surface = world.fixture(world.placement_surface);
  auto to_surface = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector3d local = surface.pose.inverse() * Eigen::Vector3d(p.x(), p.y(), surface.pose.translation().z());
    const double dx = std::max(std::abs(local.x()) - surface.size.x() / 2, 0.0);
    const double dy = std::max(std::abs(local.y()) - surface.size.y() / 2, 0.0);
    return std::hypot(dx, dy);
  };
  // Within reach of one place to within reach of another.
  auto leg = [&](double d, double reaches) { return std::max(d - reaches * reach, 0.0); };
  std::vector<std::size_t> order(world.jars.size());
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    // From the start to within reach of the first jar; after each place
    // the base stands within reach of the surface.
    const Eigen::Vector2d start(world.robot_start.x, world.robot_start.y);
    double d = 0;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const Eigen::Vector2d jar = world.jars[order[k]].base.head<2>();
      d += k == 0 ? leg((jar - start).norm(), 1) : leg(to_surface(jar), 2);
      d += leg(to_surface(jar), 2);
    }
    best = std::min(best, d);
  } while (order.size() <= 8 && std::next_permutation(order.begin(), order.end()));
  if (order.empty()) best = 0;

  // Every grasp closes the fingers from open onto the jar, every place
  // opens them again: the one joint motion each jar needs, whatever the arm does.
  double fingers = 0;
  for (const auto& name : robot.gripper.finger_joints) {
    const auto& j = robot.joint(name);
    for (const auto& jar : world.jars)
      if (j.velocity > 0) fingers = std::max(fingers, 2 * std::max(j.upper - jar.grasp_radius, 0.0) / j.velocity);
  }
  return best / speed + fingers * static_cast<double>(world.jars.size());
}

}  // namespace tiago::eval
