#pragma once
/// @file
/// Ray casting against boxes, cylinders and spheres, over a bounding-volume
/// hierarchy: the one geometric engine behind the lidar, the RGB-D camera
/// and the spectator pictures.

#include <Eigen/Geometry>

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
  /// Entry distance of the ray into the box within [0, t_max], if it enters.
  bool hit(const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir, double t_max) const;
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

  const std::vector<Primitive>& primitives() const { return prims_; }
  std::size_t size() const { return prims_.size(); }

 private:
  struct Node {
    Aabb box;
    int left{-1}, right{-1};  ///< children; leaves have left == -1
    int first{0}, count{0};   ///< leaf: range in order_
  };
  int build_node(int first, int count);

  std::vector<Primitive> prims_;
  std::vector<Eigen::Isometry3d> inverses_;  ///< of each primitive's pose, from build()
  std::vector<Aabb> bounds_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace tiago::sim
