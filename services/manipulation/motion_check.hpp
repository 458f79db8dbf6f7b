#pragma once
/// @file
/// Whether the arm touches the scene: every link of the torso lift, the
/// arm, the gripper and the fingers (and a held jar) approximated by
/// spheres, each tested against the height map of an ArmScene at a joint
/// configuration and a base pose; and a straight joint-space motion
/// checked configuration by configuration. Knows nothing of DDS.
///
/// The sphere decomposition is the usual one of sphere-based collision
/// checkers (CHOMP, STOMP, cuRobo): each link shape becomes a row or a grid
/// of equal spheres inscribed in its thinnest dimension. The union lies
/// inside the shape and misses at most 0.42 r of it at edges and rims (r
/// the sphere radius), which the scene's margin is there to cover.

#include "common/robot/kinematics.hpp"
#include "common/robot/pose_filter.hpp"
#include "services/manipulation/arm_scene.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace tiago::manipulation {

/// A sphere fixed to a link: centre in the link frame, m.
struct ArmSphere {
  int link{0};                   ///< index into Kinematics::link_names()
  Eigen::Vector3d centre{0, 0, 0};
  double radius{0};
};

/// Spheres inside a shape (in the shape's link frame), none thinner than
/// `min_radius` (a thin plate gets spheres of that radius, poking out of it).
std::vector<ArmSphere> decompose(const robot::Shape& shape, int link, double min_radius = 0.01);

/// A jar in the gripper: a vertical cylinder centred at hold_frame, along
/// the gripper's z axis.
/// A jar, upright; when held by a grasp of `grasp_pitch` (TaskConfig), its
/// axis leans by that from the grasp frame's z axis.
struct HeldObject {
  double radius{0.045};   ///< m
  double height{0.115};   ///< m
  double grasp_pitch{0};  ///< rad
};

struct ArmModelConfig {
  /// The links checked: the torso lift, the arm, the gripper, the fingers.
  /// The base and the fixed torso are navigation's business; the head is not moved by plans.
  std::vector<std::string> links{"torso_lift_link", "arm_1_link", "arm_2_link", "arm_3_link",
                                 "arm_4_link",      "arm_5_link", "arm_6_link", "arm_7_link",
                                 "gripper_link",    "gripper_left_finger_link", "gripper_right_finger_link"};
  double min_radius{0.01};  ///< m
  std::string hold_frame{"hold_frame"};  ///< where a held jar's axis is (the robot description's)
};

/// The arm as spheres.
class ArmModel {
 public:
  /// @throws std::invalid_argument for an unknown link or grasp frame.
  explicit ArmModel(const robot::Kinematics& kinematics, ArmModelConfig config = {});
  const robot::Kinematics& kinematics() const { return kinematics_; }
  const std::vector<ArmSphere>& spheres() const { return spheres_; }
  /// A held object's spheres, on the grasp frame's parent link.
  std::vector<ArmSphere> held_spheres(const HeldObject& held) const;

 private:
  robot::Kinematics kinematics_;
  ArmModelConfig config_;
  std::vector<ArmSphere> spheres_;
  int grasp_link_{0};
  Eigen::Isometry3d grasp_in_link_{Eigen::Isometry3d::Identity()};
};

/// The base on the floor, world frame.
using BasePose = robot::PlanarPose;

/// Where the arm would touch the scene.
struct Collision {
  std::string link;               ///< "arm_4_link", or "the held jar"
  Eigen::Vector3d point{0, 0, 0}; ///< the sphere's centre, world, m
  grid::Cell cell;                ///< the scene cell it reaches
  std::string obstacle;           ///< "east_counter", "an obstacle of the map", "jam_red"
  double top{0};                  ///< of the cell, world z, m
};
/// "arm_4_link would touch east_counter at (1.43, 0.70, 0.87)".
std::string describe(const Collision& c);

/// The outcome of a straight joint-space motion check.
struct MotionCheck {
  bool free{true};
  std::optional<Collision> collision;  ///< the first, along the motion
  Eigen::VectorXd at;                  ///< the first colliding configuration
  double fraction{0};                  ///< of the motion where it collides (0 at the start)
  int configurations{0};               ///< checked
};

/// The arm of `model` against `scene` from a base pose, holding an object
/// or not. Keeps references to the model and the scene: both must outlive it.
class ArmChecker {
 public:
  ArmChecker(const ArmModel& model, const ArmScene& scene, const BasePose& base,
             std::optional<HeldObject> held = std::nullopt);
  /// The same, holding `held` (or nothing).
  ArmChecker holding(std::optional<HeldObject> held) const;
  /// The same, with `object` (a vertical column, world) grown by `margin`
  /// checked besides the scene: the jar about to be grasped, which the
  /// scene leaves out for the approach onto it, on the way to the pre-grasp.
  ArmChecker with_object(const SceneObject& object, double margin) const;

  /// Where the arm at q (every moving joint, Kinematics order) touches the
  /// scene grown by its margin, or nothing.
  /// @throws std::invalid_argument if q has the wrong size.
  std::optional<Collision> check(const Eigen::VectorXd& q) const;
  bool free(const Eigen::VectorXd& q) const { return !check(q); }

  /// Checks the straight joint-space motion a -> b at configurations no
  /// joint step apart more than max_step (rad, or m for the torso), both
  /// ends included (the start only if `include_start`), in order.
  MotionCheck check_motion(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double max_step = 0.02,
                           bool include_start = true) const;

  const ArmModel& model() const { return *model_; }
  const ArmScene& scene() const { return *scene_; }
  const BasePose& base() const { return base_; }
  const std::optional<HeldObject>& held() const { return held_; }

 private:
  const ArmModel* model_;
  const ArmScene* scene_;
  BasePose base_;
  std::optional<HeldObject> held_;
  std::vector<ArmSphere> held_spheres_;
  Eigen::Isometry3d base_in_world_;
  struct Extra {
    SceneObject object;
    double margin;
  };
  std::vector<Extra> extra_;
};

}  // namespace tiago::manipulation
