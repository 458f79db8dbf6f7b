#include "simulator/contact.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace tiago::sim {
namespace {

using Eigen::Vector3d;

Primitive shrunk(Primitive p, double by) {
  p.half = (p.half.array() - by).cwiseMax(1e-6);
  return p;
}

/// A point of the Minkowski difference a - b, farthest along d.
Vector3d support_difference(const Primitive& a, const Primitive& b, const Vector3d& d) {
  return support(a, d) - support(b, -d);
}

/// (u x v) x u: perpendicular to u, in the plane of u and v, towards v.
Vector3d towards(const Vector3d& u, const Vector3d& v) { return u.cross(v).cross(u); }

/// The simplex's newest point is last. Each case keeps the feature of the
/// simplex nearest the origin and points `d` from it towards the origin;
/// true once the origin is enclosed (or lies on the simplex).
class Simplex {
 public:
  void push(const Vector3d& p) { points_[static_cast<std::size_t>(n_++)] = p; }
  bool evolve(Vector3d& d) {
    switch (n_) {
      case 2: return line(d);
      case 3: return triangle(d);
      default: return tetrahedron(d);
    }
  }

 private:
  void set(std::initializer_list<Vector3d> ps) {
    n_ = 0;
    for (const auto& p : ps) push(p);
  }
  bool line(Vector3d& d) {
    const Vector3d a = points_[1], b = points_[0];
    const Vector3d ab = b - a, ao = -a;
    if (ab.dot(ao) > 0) {
      d = towards(ab, ao);
      if (d.squaredNorm() < 1e-24) return true;  // on the segment
      set({b, a});
    } else {
      set({a});
      d = ao;
    }
    return false;
  }
  bool triangle(Vector3d& d) {
    const Vector3d a = points_[2], b = points_[1], c = points_[0];
    const Vector3d ab = b - a, ac = c - a, ao = -a, abc = ab.cross(ac);
    if (abc.cross(ac).dot(ao) > 0) {
      if (ac.dot(ao) > 0) {
        set({c, a});
        d = towards(ac, ao);
        return d.squaredNorm() < 1e-24;
      }
      set({b, a});
      return line(d);
    }
    if (ab.cross(abc).dot(ao) > 0) {
      set({b, a});
      return line(d);
    }
    const double side = abc.dot(ao);
    if (std::abs(side) < 1e-18) return true;  // in the triangle
    if (side > 0) {
      set({c, b, a});
      d = abc;
    } else {
      set({b, c, a});
      d = -abc;
    }
    return false;
  }
  bool tetrahedron(Vector3d& d) {
    const Vector3d a = points_[3], b = points_[2], c = points_[1], e = points_[0];
    const Vector3d ab = b - a, ac = c - a, ae = e - a, ao = -a;
    if (ab.cross(ac).dot(ao) > 0) {
      set({c, b, a});
      return triangle(d);
    }
    if (ac.cross(ae).dot(ao) > 0) {
      set({e, c, a});
      return triangle(d);
    }
    if (ae.cross(ab).dot(ao) > 0) {
      set({b, e, a});
      return triangle(d);
    }
    return true;
  }

  std::array<Vector3d, 4> points_;
  int n_{0};
};

}  // namespace

Vector3d support(const Primitive& p, const Vector3d& direction) {
  const Vector3d d = p.pose.linear().transpose() * direction;
  Vector3d local;
  switch (p.shape) {
    case Primitive::Shape::kBox:
      for (int i = 0; i < 3; ++i) local[i] = d[i] >= 0 ? p.half[i] : -p.half[i];
      break;
    case Primitive::Shape::kCylinder: {
      const double n = std::hypot(d.x(), d.y());
      local.x() = n > 1e-12 ? p.half.x() * d.x() / n : 0.0;
      local.y() = n > 1e-12 ? p.half.x() * d.y() / n : 0.0;
      local.z() = d.z() >= 0 ? p.half.z() : -p.half.z();
      break;
    }
    case Primitive::Shape::kSphere: {
      const double n = d.norm();
      local = n > 1e-12 ? Vector3d(p.half.x() * d / n) : Vector3d(p.half.x(), 0, 0);
      break;
    }
  }
  return p.pose * local;
}

bool overlap(const Primitive& a_in, const Primitive& b_in, double margin) {
  const Primitive a = margin > 0 ? shrunk(a_in, margin / 2) : a_in;
  const Primitive b = margin > 0 ? shrunk(b_in, margin / 2) : b_in;
  Vector3d d = b.pose.translation() - a.pose.translation();
  if (d.squaredNorm() < 1e-24) return true;  // the same centre: each holds the other's
  Simplex simplex;
  Vector3d s = support_difference(a, b, d);
  simplex.push(s);
  d = -s;
  // Each step either finds a point past the origin or proves none exists;
  // a few dozen suffice for these shapes. A search that has not ended by
  // then is at a touching contact, which does not count.
  for (int i = 0; i < 64; ++i) {
    if (d.squaredNorm() < 1e-24) return true;
    const Vector3d p = support_difference(a, b, d);
    if (p.dot(d) <= 0) return false;
    simplex.push(p);
    if (simplex.evolve(d)) return true;
  }
  return false;
}

}  // namespace tiago::sim
