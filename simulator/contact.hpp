#pragma once
/// @file
/// Which convex shapes overlap: the simulator's contact detection between
/// the robot (every link, the base, a carried jar) and the world (fixtures,
/// jars, boxes), reported to the judge. Pure geometry on the ray caster's
/// primitives; no Simbody, no DDS.
///
/// The test is GJK's (E. G. Gilbert, D. W. Johnson, S. S. Keerthi, "A fast
/// procedure for computing the distance between complex objects in
/// three-dimensional space", IEEE J. Robotics and Automation 4(2), 1988),
/// in its boolean form: two convex sets overlap when their Minkowski
/// difference holds the origin, searched with the shapes' support points.

#include "simulator/raycast.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <string>
#include <vector>

namespace tiago::sim {

/// The point of `p` farthest along `direction` (world; need not be unit).
Eigen::Vector3d support(const Primitive& p, const Eigen::Vector3d& direction);

/// Whether two primitives share a volume deeper than `margin` (m): each is
/// shrunk by margin/2 along every direction before the test, so that
/// shapes resting face to face (a jar on a worktop) do not count.
bool overlap(const Primitive& a, const Primitive& b, double margin = 0.0);

/// One contact as the judge sees it: a robot part meeting something.
struct ContactEvent {
  double time_s{0};
  std::string robot_part;  ///< a link of the robot, "base", or "carried <object>"
  std::string other;       ///< a fixture or an object of the world
  Eigen::Vector3d where{Eigen::Vector3d::Zero()};  ///< world, m: the middle of the overlap's bounds
};

/// Turns the pairs that overlap at each step into events: a pair is
/// reported when it starts to overlap, not again while it stays in contact
/// or while it parts and meets again within `rest_s` (an arm pushing a jar
/// along touches it on and off).
class ContactLog {
 public:
  struct Body {
    std::string name;
    Primitive shape;
  };
  /// One step: `robot` against `world`; `allowed(i, j)` exempts a pair
  /// (robot body i, world body j), such as the fingers on the jar they grasp.
  /// Returns the events of this step, which are also kept.
  template <class Allowed>
  std::vector<ContactEvent> update(double time_s, const std::vector<Body>& robot, const std::vector<Body>& world,
                                   Allowed&& allowed, double margin, double rest_s = 0.5);
  /// A contact found elsewhere (the base, stopped before it overlaps; a
  /// pushed chair held against it), counted as update() counts its pairs:
  /// once while the pair stays in touch or meets again within `rest_s`.
  /// Returns whether it is a new event.
  bool touch(const ContactEvent& e, double rest_s = 0.5);
  const std::vector<ContactEvent>& events() const { return events_; }

 private:
  struct Active {
    std::string part, other;
    double last_s;  ///< when they last overlapped
  };
  std::vector<Active>::iterator active(const std::string& part, const std::string& other) {
    return std::find_if(active_.begin(), active_.end(),
                        [&](const Active& x) { return x.part == part && x.other == other; });
  }
  std::vector<Active> active_;
  std::vector<ContactEvent> events_;
};

template <class Allowed>
std::vector<ContactEvent> ContactLog::update(double time_s, const std::vector<Body>& robot,
                                             const std::vector<Body>& world, Allowed&& allowed, double margin,
                                             double rest_s) {
  std::vector<ContactEvent> started;
  std::vector<Aabb> world_bounds;
  world_bounds.reserve(world.size());
  for (const auto& w : world) world_bounds.push_back(w.shape.bounds());
  for (std::size_t i = 0; i < robot.size(); ++i) {
    const Aabb a = robot[i].shape.bounds();
    for (std::size_t j = 0; j < world.size(); ++j) {
      const Aabb& b = world_bounds[j];
      if ((a.hi.array() < b.lo.array()).any() || (b.hi.array() < a.lo.array()).any()) continue;
      if (allowed(i, j) || !overlap(robot[i].shape, world[j].shape, margin)) continue;
      const auto it = active(robot[i].name, world[j].name);
      if (it != active_.end()) {
        it->last_s = time_s;
        continue;
      }
      active_.push_back({robot[i].name, world[j].name, time_s});
      const Eigen::Vector3d lo = a.lo.cwiseMax(b.lo), hi = a.hi.cwiseMin(b.hi);
      started.push_back({time_s, robot[i].name, world[j].name, (lo + hi) / 2});
    }
  }
  std::erase_if(active_, [&](const Active& x) { return time_s - x.last_s > rest_s; });
  events_.insert(events_.end(), started.begin(), started.end());
  return started;
}

inline bool ContactLog::touch(const ContactEvent& e, double rest_s) {
  const auto it = active(e.robot_part, e.other);
  if (it != active_.end() && e.time_s - it->last_s <= rest_s) {
    it->last_s = e.time_s;
    return false;
  }
  if (it != active_.end()) it->last_s = e.time_s;
  else active_.push_back({e.robot_part, e.other, e.time_s});
  events_.push_back(e);
  return true;
}

}  // namespace tiago::sim
