#include "simulator/raycast.hpp"

#include <algorithm>
#include <cmath>

namespace tiago::sim {
namespace {

constexpr double kEps = 1e-9;

}  // namespace

Aabb Primitive::bounds() const {
  // Corners of the local bounding box, moved to the world. Spheres and
  // cylinders use half.x() as their radius whatever the other entries say.
  Eigen::Vector3d e = half;
  if (shape == Shape::kSphere) e = Eigen::Vector3d::Constant(half.x());
  if (shape == Shape::kCylinder) e = Eigen::Vector3d(half.x(), half.x(), half.z());
  Aabb b;
  for (int i = 0; i < 8; ++i) {
    Eigen::Vector3d c((i & 1) ? e.x() : -e.x(), (i & 2) ? e.y() : -e.y(), (i & 4) ? e.z() : -e.z());
    Eigen::Vector3d w = pose * c;
    b.lo = b.lo.cwiseMin(w);
    b.hi = b.hi.cwiseMax(w);
  }
  return b;
}

std::optional<std::pair<double, Eigen::Vector3d>> Primitive::intersect(const Eigen::Isometry3d& inv,
                                                                       const Eigen::Vector3d& origin,
                                                                       const Eigen::Vector3d& dir,
                                                                       double t_max) const {
  auto h = intersect_local(inv * origin, inv.linear() * dir, t_max);
  if (h) h->second = (pose.linear() * h->second).normalized();
  return h;
}

std::optional<std::pair<double, Eigen::Vector3d>> Primitive::intersect_local(const Eigen::Vector3d& o,
                                                                             const Eigen::Vector3d& d,
                                                                             double t_max) const {
  double best = t_max;
  Eigen::Vector3d n_local;
  bool found = false;
  auto take = [&](double t, const Eigen::Vector3d& n) {
    if (t > kEps && t <= best) {
      best = t;
      n_local = n;
      found = true;
    }
  };
  switch (shape) {
    case Shape::kBox: {
      double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
      int axis0 = 0, axis1 = 0;
      for (int a = 0; a < 3; ++a) {
        if (std::abs(d[a]) < kEps) {
          if (o[a] < -half[a] || o[a] > half[a]) return std::nullopt;
          continue;
        }
        double n = (-half[a] - o[a]) / d[a];
        double f = (half[a] - o[a]) / d[a];
        if (n > f) std::swap(n, f);
        if (n > t0) { t0 = n; axis0 = a; }
        if (f < t1) { t1 = f; axis1 = a; }
        if (t0 > t1) return std::nullopt;
      }
      // From outside the box the hit is the entry; from inside, the exit.
      if (t0 > kEps) {
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[axis0] = d[axis0] > 0 ? -1 : 1;
        take(t0, n);
      } else {
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[axis1] = d[axis1] > 0 ? 1 : -1;
        take(t1, n);
      }
      break;
    }
    case Shape::kCylinder: {
      const double r = half.x(), h = half.z();
      const double a = d.x() * d.x() + d.y() * d.y();
      if (a > kEps) {
        const double b = 2 * (o.x() * d.x() + o.y() * d.y());
        const double c = o.x() * o.x() + o.y() * o.y() - r * r;
        const double disc = b * b - 4 * a * c;
        if (disc >= 0) {
          const double sq = std::sqrt(disc);
          for (double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
            const double z = o.z() + t * d.z();
            if (std::abs(z) <= h) {
              Eigen::Vector3d p = o + t * d;
              take(t, Eigen::Vector3d(p.x(), p.y(), 0).normalized());
            }
          }
        }
      }
      if (std::abs(d.z()) > kEps) {
        for (double zc : {-h, h}) {
          const double t = (zc - o.z()) / d.z();
          const Eigen::Vector3d p = o + t * d;
          if (p.x() * p.x() + p.y() * p.y() <= r * r) take(t, Eigen::Vector3d(0, 0, zc > 0 ? 1 : -1));
        }
      }
      break;
    }
    case Shape::kSphere: {
      const double r = half.x();
      const double b = o.dot(d);
      const double c = o.squaredNorm() - r * r;
      const double disc = b * b - c;
      if (disc < 0) return std::nullopt;
      const double sq = std::sqrt(disc);
      for (double t : {-b - sq, -b + sq}) take(t, (o + t * d).normalized());
      break;
    }
  }
  if (!found) return std::nullopt;
  return std::make_pair(best, n_local);
}

int Scene::add(const Primitive& p) {
  prims_.push_back(p);
  return static_cast<int>(prims_.size()) - 1;
}

void Scene::set_pose(int index, const Eigen::Isometry3d& pose) { prims_.at(index).pose = pose; }

void Scene::build() {
  bounds_.resize(prims_.size());
  inverses_.resize(prims_.size());
  inverse_rotations_.resize(prims_.size());
  order_.resize(prims_.size());
  for (std::size_t i = 0; i < prims_.size(); ++i) {
    bounds_[i] = prims_[i].bounds();
    inverses_[i] = prims_[i].pose.inverse();
    inverse_rotations_[i] = inverses_[i].linear();
    order_[i] = static_cast<int>(i);
  }
  nodes_.clear();
  nodes_.reserve(2 * prims_.size() + 1);
  if (!prims_.empty()) build_node(0, static_cast<int>(prims_.size()));
}

int Scene::build_node(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{});
  Aabb box;
  for (int i = first; i < first + count; ++i) box.grow(bounds_[order_[i]]);
  nodes_[index].box = box;
  constexpr int kLeafSize = 2;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  // Split at the median of the centres along the longest axis.
  int axis = 0;
  (box.hi - box.lo).maxCoeff(&axis);
  auto mid = order_.begin() + first + count / 2;
  std::nth_element(order_.begin() + first, mid, order_.begin() + first + count, [&](int a, int b) {
    return bounds_[a].lo[axis] + bounds_[a].hi[axis] < bounds_[b].lo[axis] + bounds_[b].hi[axis];
  });
  const int left = build_node(first, count / 2);
  const int right = build_node(first + count / 2, count - count / 2);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

inline int Scene::usable_hint(int hint, int skip) const {
  return hint == skip || hint < 0 || hint >= static_cast<int>(prims_.size()) ? -1 : hint;
}

inline void Scene::try_hit(int p, const Eigen::Vector3d& local_origin, const Eigen::Vector3d& dir, double& limit,
                    std::optional<Hit>& best) const {
  if (auto h = prims_[p].intersect_local(local_origin, inverse_rotations_[p] * dir, limit)) {
    limit = h->first;
    best = Hit{h->first, h->second, p};  // the normal is local until in_world()
  }
}

inline std::optional<Hit> Scene::in_world(std::optional<Hit> best) const {
  if (best) best->normal = (prims_[best->primitive].pose.linear() * best->normal).normalized();
  return best;
}

template <class LocalOrigin>
std::optional<Hit> Scene::cast_with(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                                    int skip, int hint, LocalOrigin local_origin) const {
  if (nodes_.empty()) return std::nullopt;
  const Eigen::Vector3d inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
  std::optional<Hit> best;
  double limit = t_max;
  hint = usable_hint(hint, skip);
  if (hint >= 0) try_hit(hint, local_origin(hint), dir, limit, best);
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!n.box.hit(origin, inv, limit)) continue;
    if (n.left < 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const int p = order_[i];
        // The primitive's own box first: cheap, and it spares most exact tests.
        if (p == skip || p == hint || !bounds_[p].hit(origin, inv, limit)) continue;
        try_hit(p, local_origin(p), dir, limit, best);
      }
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return in_world(best);
}

std::optional<Hit> Scene::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                               int skip) const {
  return cast_with(origin, dir, t_max, skip, -1, [&](int p) -> Eigen::Vector3d { return inverses_[p] * origin; });
}

Scene::Eye Scene::eye(const Eigen::Vector3d& origin) const {
  Eye e{origin, {}};
  e.local.reserve(prims_.size());
  for (const auto& inv : inverses_) e.local.push_back(inv * origin);
  return e;
}

std::optional<Hit> Scene::cast(const Eye& eye, const Eigen::Vector3d& dir, double t_max, int skip, int hint) const {
  return cast_with(eye.origin, dir, t_max, skip, hint,
                   [&](int p) -> const Eigen::Vector3d& { return eye.local[p]; });
}

Scene::Bundle Scene::bundle(const Eye& eye, const std::array<Eigen::Vector3d, 4>& corners, double t_max) const {
  // The cone's side planes through the eye, normals pointing in.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  for (const auto& c : corners) axis += c.normalized();
  std::array<Eigen::Vector3d, 4> normals;
  for (int i = 0; i < 4; ++i) {
    normals[i] = corners[i].cross(corners[(i + 1) % 4]);
    if (normals[i].dot(axis) < 0) normals[i] = -normals[i];
  }
  // A box is out if it lies wholly outside one side, or farther than t_max.
  auto near = [&](const Aabb& b) {
    return (b.lo - eye.origin).cwiseMax(eye.origin - b.hi).cwiseMax(0.0).norm();
  };
  auto inside = [&](const Aabb& b) {
    const Eigen::Vector3d centre = (b.lo + b.hi) / 2 - eye.origin, half = (b.hi - b.lo) / 2;
    for (const auto& n : normals)
      if (n.dot(centre) + n.cwiseAbs().dot(half) < 0) return false;
    return near(b) <= t_max;
  };
  std::vector<std::pair<double, int>> found;
  if (!nodes_.empty()) {
    int stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (!inside(n.box)) continue;
      if (n.left >= 0) {
        stack[top++] = n.left;
        stack[top++] = n.right;
        continue;
      }
      for (int i = n.first; i < n.first + n.count; ++i)
        if (inside(bounds_[order_[i]])) found.emplace_back(near(bounds_[order_[i]]), order_[i]);
    }
  }
  std::sort(found.begin(), found.end());
  Bundle b;
  b.primitives.reserve(found.size());
  b.near.reserve(found.size());
  for (const auto& [d, p] : found) {
    b.near.push_back(d);
    b.primitives.push_back(p);
  }
  return b;
}

std::optional<Hit> Scene::cast(const Eye& eye, const Bundle& bundle, const Eigen::Vector3d& dir, double t_max,
                               int skip, int hint) const {
  const Eigen::Vector3d inv(1.0 / dir.x(), 1.0 / dir.y(), 1.0 / dir.z());
  std::optional<Hit> best;
  double limit = t_max;
  hint = usable_hint(hint, skip);
  if (hint >= 0) try_hit(hint, eye.local[hint], dir, limit, best);
  for (std::size_t k = 0; k < bundle.primitives.size() && bundle.near[k] <= limit; ++k) {
    const int p = bundle.primitives[k];
    if (p == skip || p == hint || !bounds_[p].hit(eye.origin, inv, limit)) continue;
    try_hit(p, eye.local[p], dir, limit, best);
  }
  return in_world(best);
}

}  // namespace tiago::sim
