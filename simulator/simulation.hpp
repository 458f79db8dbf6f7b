#pragma once
/// @file
/// The simulated robot in its world, as a plain object advanced step by
/// step: actuator commands in, sensor readings and ground truth out. No DDS
/// (the node in sim_node.hpp is the adapter) and no wall clock.
///
/// What is simulated today: the base (wheel-speed commands, acceleration
/// limit, exact arc integration) stopped by collisions with fixed geometry,
/// position servos with speed limits on all joints, the jars as Simbody
/// and cereal boxes as bodies in contact with the world (ObjectPhysics), the lidar and the
/// RGB-D camera by ray casting against the world, the jars and the robot's
/// own links, and the grasp: fingers that stall on a jar press with their
/// force limit, and the jar is attached while both press above the
/// threshold. The arm and the gripper body push jars and boxes
/// (ObjectPhysics' pushers); the arm passes through fixtures. Every contact
/// of a robot part or a carried jar with anything but the jar being grasped
/// is detected (contact.hpp) and kept for the judge (contacts()). Chairs
/// that the world file's `motions:` push slide along their paths; they
/// stop the base and are seen by the sensors, but push no object.

#include "common/clock.hpp"
#include "common/robot/kinematics.hpp"
#include "simulator/contact.hpp"
#include "simulator/kinematic_robot.hpp"
#include "simulator/object_physics.hpp"
#include "simulator/sensors.hpp"
#include "simulator/world.hpp"

#include <random>

namespace tiago::sim {

struct SimulationOptions {
  /// Seeded noise on the gps, the compass, the lidar (with dropouts) and
  /// the depth image, with the robot description's figures; off: exact.
  bool sensor_noise{false};
  double lidar_noise_sigma{0.0};  ///< m; when > 0, the lidar's noise, whether or not sensor_noise is on
  unsigned seed{1};               ///< for every random generator of the simulation
  /// s of simulation time: a wheel command older than this stops the base,
  /// as a real base controller's command timeout does; 0: commands never
  /// expire (tests that command once and step on).
  double command_timeout{0.25};
};

struct ObjectState {
  std::string name;
  Eigen::Isometry3d pose;  ///< world; jars: centre of the base
};

class Simulation {
 public:
  Simulation(World world, robot::RobotDescription description, SimulationOptions options = {});

  /// Advances time by dt (s).
  /// @throws std::invalid_argument if dt is not positive.
  void step(double dt);
  /// Simulation time: an exact count of nanoseconds, so that a clock built
  /// from it repeats exactly.
  Nanos time_ns() const { return time_; }
  double time() const { return to_seconds(time_); }

  /// Target wheel speeds (rad/s) until the next command, or until the
  /// command is older than options().command_timeout.
  std::optional<std::string> command_wheels(double left, double right);
  std::optional<std::string> command_joints(const std::vector<std::string>& names,
                                            const std::vector<double>& positions,
                                            const std::vector<double>& max_velocity) {
    return servos_.command(names, positions, max_velocity);
  }
  /// Both fingers to `position` (m each, 0..0.045) with at most `max_force`
  /// N each (0..16).
  std::optional<std::string> command_gripper(double position, double max_force);

  const Pose2& base_pose() const { return base_.pose(); }
  /// The base's pose as the gps and the compass read it: base_pose() with
  /// their noise when sensor noise is on (yaw in [-pi, pi]).
  Pose2 measured_pose();
  /// The base's pose as its wheels count it (the odom frame: where the run
  /// began is the origin): exact with sensor noise off; with it on each
  /// wheel's radius is off by odometry_sigma, so it drifts.
  const Pose2& odometry() const { return odometry_; }
  const SimulationOptions& options() const { return options_; }
  const DiffDrive& base() const { return base_; }
  const JointServos& joints() const { return servos_; }
  /// N m (N) at each joint, as joint_states reports it: the servos' efforts,
  /// the fingers' pressing force while they press on a jar.
  Eigen::VectorXd joint_efforts() const;
  const robot::Kinematics& kinematics() const { return kinematics_; }
  const robot::RobotDescription& description() const { return kinematics_.description(); }
  const World& world() const { return world_; }

  /// base_footprint in the world.
  Eigen::Isometry3d base_footprint() const;
  /// A robot link or frame in the world.
  Eigen::Isometry3d frame_in_world(const std::string& name) const;

  std::vector<float> lidar_scan();
  /// What the head camera sees; `noisy`: with the depth noise when sensor
  /// noise is on (pictures for people pass false and draw no random number).
  RgbdImage camera_image(bool noisy = true);
  /// The whole room from above, 1 cm a pixel: robot, furniture, jars, the
  /// path the base drove so far (green, 3 px), the `planned` paths over it
  /// (blue, 1 px; world x, y) and rings where the jars stood at the start.
  RgbdImage top_down_image(const std::vector<std::vector<Eigen::Vector2d>>& planned = {});
  /// Where the base has been, every 5 cm or 0.5 s (world x, y, m).
  const std::vector<Eigen::Vector2d>& trail() const { return trail_; }
  /// Force each finger's drive exerts (N, positive squeezing): its force
  /// limit while it is stalled against an object, else 0.
  std::pair<double, double> finger_forces() const { return {force_left_, force_right_}; }
  /// The jar held in the gripper, if any (index into world().jars).
  std::optional<std::size_t> held_jar() const { return held_; }

  /// Puts the base somewhere without driving there (scenario set-up, tests).
  void teleport(const Pose2& pose) { base_.set_pose(pose); }

  std::vector<ObjectState> objects() const;
  ObjectPhysics& physics() { return *physics_; }
  /// Every contact so far of a robot part or a carried jar with a fixture
  /// or an object, other than the gripper on the jar it grasps (a pair is
  /// counted when it starts to touch). The base is stopped by fixtures; the
  /// arm is not.
  const std::vector<ContactEvent>& contacts() const { return contacts_.events(); }
  unsigned collisions() const { return static_cast<unsigned>(contacts_.events().size()); }

 private:
  /// The fixture the robot's body overlaps at `p`, if any, of all the
  /// fixtures or of `only` (indices into world_.fixtures).
  const Fixture* base_collides(const Pose2& p, const std::vector<std::size_t>* only = nullptr) const;
  void update_scene();
  void update_gripper();
  void step_joints(double dt);
  void count_wheels(const Pose2& from, const Pose2& to);
  /// Stops the base when its last non-zero command is older than the timeout.
  void expire_wheel_command();
  void push_objects();
  void detect_contacts();
  /// Moves the chairs that the world file's `motions:` push along their
  /// paths, by their speed times `dt`. A chair that would overlap the
  /// robot's body stays where it is, touching it (a contact), until the
  /// robot has moved out of its way: it does not pass through the robot.
  void play_motions(double dt);
  Eigen::Isometry3d base_link_in_world() const;

  World world_;
  robot::Kinematics kinematics_;
  SimulationOptions options_;
  DiffDrive base_;
  JointServos servos_;
  LoadModel loads_;
  std::vector<bool> overloaded_;  ///< per joint: its load exceeds its effort (logged once)
  struct PushSphere {
    int link;
    Eigen::Vector3d centre;  ///< in the link
    double radius;
  };
  std::vector<PushSphere> push_spheres_;  ///< the arm's and gripper body's, inside their shapes
  std::unique_ptr<ObjectPhysics> physics_;
  WorldScene scene_;
  std::vector<std::pair<int, int>> robot_prims_;  ///< (primitive, link index)
  std::vector<Eigen::Isometry3d> robot_shape_offsets_;
  int base_prim_{-1};
  int camera_prim_{-1};  ///< the shape of the link the camera sits in
  std::mt19937 rng_;
  Pose2 odometry_{};
  double wheel_scale_[2]{1, 1};  ///< left, right: the odometry's radius over the true one
  Nanos time_{0};
  std::optional<Nanos> wheels_moving_since_;  ///< when the last non-zero wheel command came
  ContactLog contacts_;
  std::vector<ContactLog::Body> fixture_bodies_;  ///< the fixtures as contact shapes
  struct MovingFixtures {
    std::size_t motion;                    ///< index into world_.motions
    std::vector<std::size_t> fixtures;     ///< the chair's boxes, indices into world_.fixtures
    std::vector<Eigen::Isometry3d> start;  ///< their poses before the push
    double travelled{0};                   ///< m along the path so far
    bool held{false};                      ///< the robot is in the way
  };
  std::vector<MovingFixtures> moving_;
  std::vector<bool> gripper_link_;                ///< per link: part of the gripper (may touch the grasped jar)
  std::vector<Eigen::Vector2d> trail_;
  Nanos trail_time_{-1};
  double gripper_force_limit_{16.0};
  double gripper_force_command_{0.0};
  double force_left_{0}, force_right_{0};
  std::optional<std::size_t> held_;
  std::optional<std::size_t> between_;  ///< the jar between the finger pads, if any
  Eigen::Isometry3d held_in_grasp_{Eigen::Isometry3d::Identity()};
};

}  // namespace tiago::sim
