#pragma once
/// @file
/// The robot description (deploy/robots/tiago.yaml): kinematic tree,
/// masses, limits, geometry, sensors and named poses. Read by the simulator
/// and by the robot's services, so model and controllers share one truth.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace tiago::robot {

struct Shape {
  enum class Kind { kBox, kCylinder, kSphere };
  Kind kind{Kind::kBox};
  double size[3]{0, 0, 0};  ///< box: full extents; cylinder: radius, radius, length; sphere: r, r, r
  double xyz[3]{0, 0, 0};   ///< centre in the link frame, m
  double rpy[3]{0, 0, 0};   ///< orientation in the link frame, rad
};

struct Joint {
  enum class Type { kFixed, kRevolute, kPrismatic };
  std::string name;
  Type type{Type::kFixed};
  std::string parent, child;
  double xyz[3]{0, 0, 0};  ///< child joint frame in the parent link, m
  double rpy[3]{0, 0, 0};  ///< rad, fixed axes X-Y-Z
  double lower{0}, upper{0};  ///< rad or m
  double velocity{0};         ///< rad/s or m/s
  double effort{0};           ///< N*m or N
  double mass{0};             ///< kg of the child link
  std::vector<Shape> shapes;  ///< child link geometry
};

/// A frame rigidly attached to a link (sensors, the grasp point).
struct Frame {
  std::string name, parent;
  double xyz[3]{0, 0, 0};
  double rpy[3]{0, 0, 0};
};

struct Base {
  double wheel_radius{0.0985}, wheel_separation{0.4044}, wheel_width{0.04};
  double max_wheel_speed{10.15}, max_wheel_acceleration{5.08};
  double footprint_radius{0.265}, height{0.276}, mass{28.3}, wheel_mass{1.82};
  double base_link_height{0.0985};
};

/// The noise figures below are what the simulator adds when its sensor
/// noise is on (seeded); with it off every reading is exact.
struct Lidar {
  std::string frame;
  int beams{667};
  double field_of_view{4.18879}, range_min{0.2}, range_max{5.6}, rate{10};
  double noise_sigma{0};  ///< m, Gaussian on each return
  double dropout{0};      ///< probability that a beam returns nothing (+inf)
};

struct Camera {
  std::string frame;
  int width{320}, height{240};
  double horizontal_fov{1.04}, depth_min{0.3}, depth_max{8.0}, rate{5};
  /// Depth noise, Gaussian along the optical axis with sigma(z) =
  /// depth_noise_base + depth_noise_quadratic (z - depth_noise_offset)^2 (m).
  double depth_noise_base{0}, depth_noise_quadratic{0}, depth_noise_offset{0};
};

/// Where the base is, as a real robot's localisation reports it.
struct Localisation {
  double gps_sigma{0};      ///< m, Gaussian on x and y each
  double compass_sigma{0};  ///< rad, Gaussian on the heading
  /// Fraction: each wheel's effective radius is off by a Gaussian this
  /// wide, drawn once a run, so the wheel odometry drifts.
  double odometry_sigma{0};
};

struct Gripper {
  std::vector<std::string> finger_joints;
  double grasp_force_threshold{10.0};
};

struct RobotDescription {
  std::string name;
  std::string file;
  Base base;
  std::vector<Joint> joints;  ///< parents before children
  std::vector<Frame> frames;
  Lidar lidar;
  Camera camera;
  Localisation localisation;
  Gripper gripper;
  /// Named poses: joint name -> position.
  std::map<std::string, std::map<std::string, double>> poses;
  /// The named pose the joints are in when a run begins ("": every joint
  /// at 0, clamped to its range).
  std::string start_pose;

  /// @throws std::out_of_range for an unknown joint.
  const Joint& joint(const std::string& name) const;
  /// Names of the joints that move (revolute and prismatic), in file order.
  std::vector<std::string> movable_joints() const;
};

/// Reads and checks a description.
/// @throws tiago::config::ConfigError naming the file and key of the first
/// problem (unknown parent link, limits upside down, unknown joint in a
/// pose, ...).
RobotDescription load_robot(const std::filesystem::path& file);
RobotDescription parse_robot(const std::string& yaml, const std::string& name = "<string>");

/// The description shipped with the stack (deploy/robots/tiago.yaml of the
/// source tree, or $TIAGO_ROBOT_FILE).
std::filesystem::path default_robot_file();

}  // namespace tiago::robot
