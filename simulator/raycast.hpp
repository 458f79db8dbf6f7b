#pragma once
/// @file
/// Ray casting against boxes, cylinders and spheres, over a bounding-volume
/// hierarchy: the one geometric engine behind the lidar, the RGB-D camera
/// and the spectator pictures.

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <limits>
#include <optional>
#include <vector>

namespace tiago::sim {

struct Aabb {
  Eigen::Vector3d lo{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity())};
  Eigen::Vector3d hi{Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  void grow(const Aabb& o) {
    lo = lo.cwiseMin(o.lo);
    hi = hi.cwiseMax(o.hi);
  }
  /// Whether the ray enters the box within [0, t_max] (inline: it is the
  /// innermost test of every cast).
  bool hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir, double t_max) const {
    double t0 = 0, t1 = t_max;
    for (int a = 0; a < 3; ++a) {
      const double n = (lo[a] - origin[a]) * inv_dir[a], f = (hi[a] - origin[a]) * inv_dir[a];
      t0 = std::max(t0, std::min(n, f));
      t1 = std::min(t1, std::max(n, f));
    }
    return t0 <= t1;
  }
};

struct Primitive {
  enum class Shape { kBox, kCylinder, kSphere };
  Shape shape{Shape::kBox};
  /// World from shape coordinates (centred; a cylinder's axis is local z).
  Eigen::Isometry3d pose{Eigen::Isometry3d::Identity()};
  /// Box: half extents. Cylinder: (radius, radius, half height). Sphere: (r, r, r).
  Eigen::Vector3d half{Eigen::Vector3d::Zero()};
  int tag{0};  ///< caller's id (which object or link this belongs to)

  Aabb bounds() const;
  /// Distance along the unit ray to the first hit in (0, t_max], with the
  /// outward surface normal there.
  std::optional<std::pair<double, Eigen::Vector3d>> intersect(const Eigen::Vector3d& origin,
                                                              const Eigen::Vector3d& dir, double t_max) const {
    return intersect(pose.inverse(), origin, dir, t_max);
  }
  /// The same with `inverse` = pose.inverse() computed by the caller.
  std::optional<std::pair<double, Eigen::Vector3d>> intersect(const Eigen::Isometry3d& inverse,
                                                              const Eigen::Vector3d& origin,
                                                              const Eigen::Vector3d& dir, double t_max) const;
  /// The same in the shape's own coordinates: origin `o` and direction `d`
  /// (unit length) already moved into them; the normal is local too.
  std::optional<std::pair<double, Eigen::Vector3d>> intersect_local(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                                                    double t_max) const;
};

struct Hit {
  double distance;           ///< m along the ray
  Eigen::Vector3d normal;    ///< outward unit normal, world
  int primitive;             ///< index into Scene::primitives()
};

class Scene {
 public:
  /// Adds a primitive; call build() before casting again.
  int add(const Primitive& p);
  /// Replaces the pose of a primitive (moving objects, the robot's links).
  void set_pose(int index, const Eigen::Isometry3d& pose);
  /// (Re)builds the hierarchy over the current poses.
  void build();
  /// The nearest hit of the ray from `origin` along unit `dir` within t_max,
  /// ignoring primitive `skip`.
  std::optional<Hit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
                          int skip = -1) const;

  /// Many rays from one origin (a camera frame, a lidar sweep): the origin
  /// moved into every primitive's coordinates once, not once a ray.
  struct Eye {
    Eigen::Vector3d origin;
    std::vector<Eigen::Vector3d> local;  ///< per primitive
  };
  Eye eye(const Eigen::Vector3d& origin) const;
  /// cast() from the eye's origin: the same hits. `hint` is a primitive the
  /// ray probably hits (the one its neighbour hit): tried first, its hit
  /// bounds the search, so the hierarchy is walked only nearer than that.
  std::optional<Hit> cast(const Eye& eye, const Eigen::Vector3d& dir, double t_max, int skip = -1,
                          int hint = -1) const;

  /// The primitives that rays from the eye inside a convex cone may hit
  /// within t_max, nearest box first: a camera tile's share of the scene.
  struct Bundle {
    std::vector<int> primitives;
    std::vector<double> near;  ///< distance from the eye to each one's box, ascending
  };
  /// `corners`: four directions round the cone, in order (either way round).
  Bundle bundle(const Eye& eye, const std::array<Eigen::Vector3d, 4>& corners, double t_max) const;
  /// cast() of a ray inside the bundle's cone: the same hit, with no walk of
  /// the hierarchy, testing the bundle's primitives only as far as the
  /// nearest hit so far.
  std::optional<Hit> cast(const Eye& eye, const Bundle& bundle, const Eigen::Vector3d& dir, double t_max,
                          int skip = -1, int hint = -1) const;

  const std::vector<Primitive>& primitives() const { return prims_; }
  std::size_t size() const { return prims_.size(); }

 private:
  struct Node {
    Aabb box;
    int left{-1}, right{-1};  ///< children; leaves have left == -1
    int first{0}, count{0};   ///< leaf: range in order_
  };
  int build_node(int first, int count);
  /// A hint that may be tried: -1 if it is the skipped primitive or none.
  int usable_hint(int hint, int skip) const;
  /// Tests primitive p exactly (origin already in its coordinates); a hit
  /// nearer than `limit` becomes `best` and the new limit.
  void try_hit(int p, const Eigen::Vector3d& local_origin, const Eigen::Vector3d& dir, double& limit,
               std::optional<Hit>& best) const;
  /// `best` with its normal turned into the world.
  std::optional<Hit> in_world(std::optional<Hit> best) const;
  template <class LocalOrigin>
  std::optional<Hit> cast_with(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max, int skip,
                               int hint, LocalOrigin local_origin) const;

  std::vector<Primitive> prims_;
  std::vector<Eigen::Isometry3d> inverses_;  ///< of each primitive's pose, from build()
  std::vector<Eigen::Matrix3d> inverse_rotations_;  ///< their rotations, for directions
  std::vector<Aabb> bounds_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace tiago::sim
