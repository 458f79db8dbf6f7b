// Simbody lives in this file only; it is compiled without NDEBUG (Debian's
// Simbody was built with its debug members, facts/simbody.md). SimTK names
// are qualified: `using namespace SimTK` breaks Eigen.
#include "simulator/object_physics.hpp"

#include <Simbody.h>

#include <cmath>

namespace tiago::sim {
namespace {

/// Contact between a Brick (surface 1) and a Sphere (surface 2), which
/// Simbody 3.7 does not have: the nearest point of the brick to the
/// sphere's centre gives the depth and the normal.
class BrickSphereTracker : public SimTK::ContactTracker {
 public:
  BrickSphereTracker()
      : SimTK::ContactTracker(SimTK::ContactGeometry::Brick::classTypeId(),
                              SimTK::ContactGeometry::Sphere::classTypeId()) {}

  bool trackContact(const SimTK::Contact& prior, const SimTK::Transform& X_GB, const SimTK::ContactGeometry& brick,
                    const SimTK::Transform& X_GS, const SimTK::ContactGeometry& sphere, SimTK::Real cutoff,
                    SimTK::Contact& current) const override {
    const SimTK::Vec3& h = SimTK::ContactGeometry::Brick::getAs(brick).getHalfLengths();
    const SimTK::Real r = SimTK::ContactGeometry::Sphere::getAs(sphere).getRadius();
    const SimTK::Transform X_BS = ~X_GB * X_GS;
    const SimTK::Vec3 c = X_BS.p();
    SimTK::Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = std::clamp(c[k], -h[k], h[k]);
    SimTK::Vec3 n;
    SimTK::Real depth;
    const SimTK::Vec3 d = c - p;
    const SimTK::Real dist = d.norm();
    if (dist > 1e-12) {
      depth = r - dist;
      n = d / dist;
    } else {
      // The centre is inside: leave through the nearest face.
      int k = 0;
      SimTK::Real best = SimTK::Infinity;
      for (int a = 0; a < 3; ++a) {
        const SimTK::Real gap = h[a] - std::abs(c[a]);
        if (gap < best) {
          best = gap;
          k = a;
        }
      }
      n = SimTK::Vec3(0);
      n[k] = c[k] >= 0 ? 1 : -1;
      p[k] = n[k] * h[k];
      depth = r + best;
    }
    if (depth <= -cutoff) {
      current = SimTK::Contact();
      return true;
    }
    // Halfway between the brick's surface point and the sphere's deepest.
    const SimTK::Vec3 origin = p - n * (depth / 2);
    current = SimTK::CircularPointContact(prior.getSurface1(), SimTK::Infinity, prior.getSurface2(), r, X_BS, r, depth,
                                          origin, SimTK::UnitVec3(n));
    return true;
  }
};

SimTK::Transform to_simtk(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  return SimTK::Transform(SimTK::Rotation(SimTK::Quaternion(q.w(), q.x(), q.y(), q.z())),
                          SimTK::Vec3(T.translation().x(), T.translation().y(), T.translation().z()));
}

Eigen::Isometry3d from_simtk(const SimTK::Transform& X) {
  const SimTK::Quaternion q = X.R().convertRotationToQuaternion();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  T.translation() = Eigen::Vector3d(X.p()[0], X.p()[1], X.p()[2]);
  return T;
}

/// An object's solid, in its body frame (origin at the centre of its base).
struct Solid {
  bool cylinder{true};
  SimTK::Vec3 half{0};  ///< cylinder: (radius, radius, height / 2); box: half extents
};

/// The point of the solid nearest to `c` (body frame), the outward normal
/// there, and how deep a sphere of radius r at c reaches into the solid.
struct Nearest {
  SimTK::Vec3 point, normal;
  double depth;
};
Nearest nearest(const Solid& solid, const SimTK::Vec3& c_body, double r) {
  const SimTK::Vec3 c = c_body - SimTK::Vec3(0, 0, solid.half[2]);  // from the solid's centre
  const SimTK::Vec3& h = solid.half;
  SimTK::Vec3 p = c;
  bool inside = true;
  if (solid.cylinder) {
    const double rho = std::hypot(c[0], c[1]);
    if (rho > h[0]) {
      p[0] = c[0] * h[0] / rho;
      p[1] = c[1] * h[0] / rho;
      inside = false;
    }
  } else {
    for (int k = 0; k < 2; ++k) {
      if (std::abs(c[k]) > h[k]) inside = false;
      p[k] = std::clamp(c[k], -h[k], h[k]);
    }
  }
  if (std::abs(c[2]) > h[2]) inside = false;
  p[2] = std::clamp(c[2], -h[2], h[2]);
  const SimTK::Vec3 lift(0, 0, h[2]);
  if (!inside) {
    const SimTK::Vec3 d = c - p;
    const double dist = d.norm();
    return {p + lift, d / dist, r - dist};
  }
  // The centre is inside: out through the nearest face.
  double side = 0;
  SimTK::Vec3 n(0);
  if (solid.cylinder) {
    const double rho = std::hypot(c[0], c[1]);
    side = h[0] - rho;
    n = rho > 1e-12 ? SimTK::Vec3(c[0] / rho, c[1] / rho, 0) : SimTK::Vec3(1, 0, 0);
  } else {
    const int k = h[0] - std::abs(c[0]) < h[1] - std::abs(c[1]) ? 0 : 1;
    side = h[k] - std::abs(c[k]);
    n[k] = c[k] >= 0 ? 1 : -1;
  }
  const double vertical = h[2] - std::abs(c[2]);
  if (vertical < side) {
    side = vertical;
    n = SimTK::Vec3(0, 0, c[2] >= 0 ? 1 : -1);
  }
  return {c + n * side + lift, n, r + side};
}

/// The robot's spheres pushing the objects: a penalty contact of our own,
/// as Simbody's contact needs surfaces on bodies it moves itself.
class PushForce : public SimTK::Force::Custom::Implementation {
 public:
  PushForce(const std::vector<SimTK::MobilizedBody::Free>& bodies, const ObjectPhysicsOptions& o)
      : bodies_(bodies), options_(o) {}

  std::vector<Solid> solids;
  std::vector<Pusher> from, to;
  double t0{0}, t1{1};
  int skip{-1};

  void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    if (to.empty()) return;
    const double span = std::max(t1 - t0, 1e-9);
    const double a = std::clamp((state.getTime() - t0) / span, 0.0, 1.0);
    for (std::size_t i = 0; i < bodies_.size(); ++i) {
      if (static_cast<int>(i) == skip) continue;
      const SimTK::Transform& X = bodies_[i].getBodyTransform(state);
      for (std::size_t k = 0; k < to.size(); ++k) {
        const Eigen::Vector3d c = from[k].centre + a * (to[k].centre - from[k].centre);
        const SimTK::Vec3 c_G(c.x(), c.y(), c.z());
        const Nearest n = nearest(solids[i], ~X * c_G, to[k].radius);
        if (n.depth <= 0) continue;
        const SimTK::Vec3 normal = X.R() * n.normal;
        const Eigen::Vector3d vp = (to[k].centre - from[k].centre) / span;
        const SimTK::Vec3 v = bodies_[i].findStationVelocityInGround(state, n.point) - SimTK::Vec3(vp.x(), vp.y(), vp.z());
        // The depth grows at vn (> 0 while the two approach): Hunt-Crossley
        // damping, which takes energy out of the contact both ways.
        const double vn = ~v * normal;
        const double fn = std::max(0.0, options_.push_stiffness * n.depth * (1 + options_.push_dissipation * vn));
        const SimTK::Vec3 vt = v - vn * normal;
        const SimTK::Vec3 f = -fn * normal - options_.push_friction * fn / (vt.norm() + options_.push_slip) * vt;
        bodies_[i].applyForceToBodyPoint(state, n.point, f, body_forces);
      }
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const std::vector<SimTK::MobilizedBody::Free>& bodies_;
  ObjectPhysicsOptions options_;
};

}  // namespace

struct ObjectPhysics::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::ContactTrackerSubsystem tracker{system};
  SimTK::CompliantContactSubsystem contact{system, tracker};
  std::vector<SimTK::MobilizedBody::Free> bodies;  ///< jars, then boxes
  SimTK::State state;
  std::unique_ptr<SimTK::SemiExplicitEuler2Integrator> integrator;
  std::unique_ptr<SimTK::TimeStepper> stepper;
  double step{0.001};
  PushForce* push{nullptr};  ///< owned by the force subsystem
};

ObjectPhysics::ObjectPhysics(const World& world, ObjectPhysicsOptions o)
    : impl_(std::make_unique<Impl>()), options_(o) {
  auto& s = *impl_;
  s.step = o.step;
  s.tracker.adoptContactTracker(new BrickSphereTracker());
  SimTK::Force::Gravity(s.forces, s.matter, -SimTK::ZAxis, 9.81);
  const SimTK::ContactMaterial material(o.stiffness, o.dissipation, o.static_friction, o.dynamic_friction,
                                        o.viscous_friction);
  SimTK::MobilizedBody& ground = s.matter.Ground();
  // Every fixed surface is one clique: the world never collides with itself.
  const SimTK::ContactCliqueId world_clique = SimTK::ContactSurface::createNewContactClique();
  // The floor: a half-space whose outward normal (-x in its frame) is +z.
  ground.updBody().addContactSurface(
      SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0)),
      SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), material).joinClique(world_clique));
  for (const auto& f : world.fixtures) {
    ground.updBody().addContactSurface(
        to_simtk(f.pose),
        SimTK::ContactSurface(SimTK::ContactGeometry::Brick(SimTK::Vec3(f.size.x() / 2, f.size.y() / 2, f.size.z() / 2)),
                              material)
            .joinClique(world_clique));
  }
  for (const auto& j : world.jars) {
    names_.push_back(j.name);
    // A solid cylinder about its base centre: inertia shifted from the COM.
    const double m = j.mass, R = j.radius, H = j.height;
    const SimTK::Vec3 com(0, 0, H / 2);
    const SimTK::Inertia central(m * (3 * R * R + H * H) / 12, m * (3 * R * R + H * H) / 12, m * R * R / 2);
    SimTK::Body::Rigid body(SimTK::MassProperties(m, com, central.shiftFromMassCenter(-com, m)));
    const SimTK::ContactCliqueId jar_clique = SimTK::ContactSurface::createNewContactClique();
    const double rs = o.sphere_radius;
    for (int k = 0; k < o.base_spheres; ++k) {
      const double a = 2 * SimTK::Pi * k / o.base_spheres;
      body.addContactSurface(SimTK::Vec3((R - rs) * std::cos(a), (R - rs) * std::sin(a), rs),
                             SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(rs), material).joinClique(jar_clique));
    }
    SimTK::MobilizedBody::Free mob(ground, SimTK::Transform(), body, SimTK::Transform());
    s.bodies.push_back(mob);
  }
  for (const auto& b : world.boxes) {
    names_.push_back(b.name);
    // A solid box about the centre of its bottom face; it touches the world
    // through a sphere in each corner (Simbody has no brick-brick contact).
    const double m = b.mass;
    const SimTK::Vec3 h(b.size.x() / 2, b.size.y() / 2, b.size.z() / 2);
    const SimTK::Vec3 com(0, 0, h[2]);
    const SimTK::Inertia central(m * (4 * h[1] * h[1] + 4 * h[2] * h[2]) / 12, m * (4 * h[0] * h[0] + 4 * h[2] * h[2]) / 12,
                                 m * (4 * h[0] * h[0] + 4 * h[1] * h[1]) / 12);
    SimTK::Body::Rigid body(SimTK::MassProperties(m, com, central.shiftFromMassCenter(-com, m)));
    const SimTK::ContactCliqueId clique = SimTK::ContactSurface::createNewContactClique();
    const double rs = o.sphere_radius;
    for (int c = 0; c < 8; ++c) {
      const SimTK::Vec3 corner((c & 1 ? 1 : -1) * (h[0] - rs), (c & 2 ? 1 : -1) * (h[1] - rs),
                               (c & 4) ? 2 * h[2] - rs : rs);
      body.addContactSurface(corner,
                             SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(rs), material).joinClique(clique));
    }
    s.bodies.push_back(SimTK::MobilizedBody::Free(ground, SimTK::Transform(), body, SimTK::Transform()));
  }
  auto push = std::make_unique<PushForce>(s.bodies, o);
  for (const auto& j : world.jars) push->solids.push_back({true, SimTK::Vec3(j.radius, j.radius, j.height / 2)});
  for (const auto& b : world.boxes) push->solids.push_back({false, SimTK::Vec3(b.size.x(), b.size.y(), b.size.z()) / 2});
  s.push = push.get();
  SimTK::Force::Custom(s.forces, push.release());
  s.system.realizeTopology();
  s.state = s.system.getDefaultState();
  auto initial = [](const Eigen::Vector3d& base, double yaw) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(base);
    T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    return to_simtk(T);
  };
  for (std::size_t i = 0; i < world.jars.size(); ++i)
    s.bodies[i].setQToFitTransform(s.state, initial(world.jars[i].base, world.jars[i].yaw));
  for (std::size_t i = 0; i < world.boxes.size(); ++i)
    s.bodies[world.jars.size() + i].setQToFitTransform(s.state, initial(world.boxes[i].base, world.boxes[i].yaw));
  s.integrator = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(s.system);
  s.integrator->setFixedStepSize(o.step);
  s.stepper = std::make_unique<SimTK::TimeStepper>(s.system, *s.integrator);
  s.stepper->initialize(s.state);
  constexpr double kSettleStep = 0.01;
  for (double t = 0; t < o.settle_max && still_for_ < o.sleep_after; t += kSettleStep) integrate(kSettleStep);
}

ObjectPhysics::~ObjectPhysics() = default;

void ObjectPhysics::advance(double dt) {
  const long steps = std::lround(dt / impl_->step);
  const double span = static_cast<double>(steps) * impl_->step;
  time_ += span;
  if (asleep_) return;
  // The pushers' move spans this advance, in the integrator's time.
  impl_->push->t0 = impl_->stepper->getTime();
  impl_->push->t1 = impl_->push->t0 + span;
  integrate(span);
}

void ObjectPhysics::integrate(double span) {
  auto& s = *impl_;
  s.stepper->stepTo(s.stepper->getTime() + span);
  const auto& st = s.integrator->getState();
  bool still = true;
  for (const auto& j : s.bodies) {
    const SimTK::SpatialVec v = j.getBodyVelocity(st);
    still = still && v[0].norm() < options_.sleep_speed && v[1].norm() < options_.sleep_speed;
  }
  still_for_ = still ? still_for_ + span : 0.0;
  if (options_.sleep && still_for_ >= options_.sleep_after) asleep_ = true;
}

void ObjectPhysics::set_pushers(const std::vector<Pusher>& pushers, int skip) {
  auto& push = *impl_->push;
  push.from = push.to.size() == pushers.size() ? push.to : pushers;
  push.to = pushers;
  push.skip = skip;
  if (!asleep_) return;
  const auto& st = impl_->integrator->getState();
  for (std::size_t i = 0; i < impl_->bodies.size(); ++i) {
    if (static_cast<int>(i) == skip) continue;
    const SimTK::Transform& X = impl_->bodies[i].getBodyTransform(st);
    for (const auto& p : pushers)
      if (nearest(push.solids[i], ~X * SimTK::Vec3(p.centre.x(), p.centre.y(), p.centre.z()), p.radius).depth > 0) {
        wake();
        return;
      }
  }
}

void ObjectPhysics::wake() {
  asleep_ = false;
  still_for_ = 0;
}

double ObjectPhysics::time() const { return time_; }

Eigen::Isometry3d ObjectPhysics::pose(std::size_t i) const {
  const auto& st = impl_->integrator->getState();
  return from_simtk(impl_->bodies.at(i).getBodyTransform(st));
}

double ObjectPhysics::speed(std::size_t i) const {
  const auto& st = impl_->integrator->getState();
  return impl_->bodies.at(i).getBodyOriginVelocity(st).norm();
}

void ObjectPhysics::place(std::size_t i, const Eigen::Isometry3d& pose, bool wake_up) {
  auto& s = *impl_;
  SimTK::State st = s.integrator->getState();
  s.bodies.at(i).setQToFitTransform(st, to_simtk(pose));
  s.bodies.at(i).setUToFitVelocity(st, SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  s.stepper->initialize(st);
  if (wake_up) wake();
}

}  // namespace tiago::sim
