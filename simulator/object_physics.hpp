#pragma once
/// @file
/// Contact physics of the movable objects (jars and cereal boxes) on
/// Simbody 3.7: free bodies that rest on the counter, slide and tip when
/// pushed and fall when dropped, against the world's fixed boxes and the
/// floor.
///
/// Built on what facts/simbody.md measured: a jar touches the world through
/// spheres round its base; counter and table tops are Bricks; Simbody has
/// no sphere-brick contact, so a small tracker here supplies one (a box
/// touches through a sphere in each corner; a
/// circular point contact for the stock Hertz model); SemiExplicitEuler2 at
/// a fixed 1 ms step, which repeats bitwise. The header is Simbody-free:
/// translation units that include Simbody must be built without NDEBUG.

#include "simulator/world.hpp"

#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

namespace tiago::sim {

struct ObjectPhysicsOptions {
  double step{0.001};             ///< s, fixed integrator step
  double stiffness{1e6};          ///< Pa, Hertz contact (plastic-like, as a jar on wood)
  double dissipation{1.0};        ///< s/m
  double static_friction{0.6};
  double dynamic_friction{0.5};
  double viscous_friction{0.0};
  int base_spheres{8};            ///< contact spheres round a jar's base
  double sphere_radius{0.004};    ///< m
  /// Let the objects sleep (no integration) once all have rested for
  /// sleep_after seconds below sleep_speed; place() and wake() wake them.
  bool sleep{true};
  double sleep_speed{1e-4};       ///< m/s and rad/s
  double sleep_after{0.5};        ///< s
  /// A run starts from a world at rest: before time 0 the objects settle
  /// into their contacts until they have been still for sleep_after, for at
  /// most this long (s; 0 leaves them exactly where the world file puts them).
  double settle_max{5.0};
  /// The robot's push on an object: a penalty contact (N/m of depth, s/m of
  /// approach speed) with Coulomb friction regularised below push_slip.
  double push_stiffness{5e3};
  double push_dissipation{1.0};
  double push_friction{0.5};
  double push_slip{0.01};  ///< m/s
};

/// A sphere of the robot's body that pushes the objects.
struct Pusher {
  Eigen::Vector3d centre{Eigen::Vector3d::Zero()};  ///< world
  double radius{0};
};

class ObjectPhysics {
 public:
  explicit ObjectPhysics(const World& world, ObjectPhysicsOptions options = {});
  ~ObjectPhysics();
  ObjectPhysics(const ObjectPhysics&) = delete;
  ObjectPhysics& operator=(const ObjectPhysics&) = delete;

  /// Advances by dt (s), in whole integrator steps.
  void advance(double dt);
  double time() const;

  /// Object names: the jars, then the boxes, in the world file's order.
  const std::vector<std::string>& names() const { return names_; }
  /// Pose of object i: the centre of its base (bottom face), in the world.
  Eigen::Isometry3d pose(std::size_t i) const;
  /// Speed of object i's base centre (m/s).
  double speed(std::size_t i) const;
  /// Puts object i at `pose` (base centre) at rest, and wakes the objects
  /// unless `wake` is false (a jar held in the gripper is moved each step
  /// without disturbing the others).
  void place(std::size_t i, const Eigen::Isometry3d& pose, bool wake = true);
  /// Where the robot's pushing spheres will be at the end of the next
  /// advance(): they move there in a straight line from where they were,
  /// push the objects they overlap and wake sleeping objects they touch.
  /// The robot is position-controlled and does not give way. Object `skip`
  /// (the one in the gripper) is not pushed.
  void set_pushers(const std::vector<Pusher>& pushers, int skip = -1);
  /// Integrates again from the next advance() on.
  void wake();
  bool asleep() const { return asleep_; }

 private:
  /// Integrates span (s) and tracks how long the objects have been still.
  void integrate(double span);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::string> names_;
  ObjectPhysicsOptions options_;
  bool asleep_{false};
  double still_for_{0};
  double time_{0};
};

}  // namespace tiago::sim
