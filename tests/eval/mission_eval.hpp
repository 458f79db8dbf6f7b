#pragma once
/// @file
/// Evaluation only (ground truth): where the jars ended and whether the
/// mission succeeded: each jar on the placement surface (the kitchen
/// table's top), upright (tilt under 10 degrees), not touching another.

#include "common/robot/robot_description.hpp"
#include "simulator/world.hpp"

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace tiago::eval {

struct ObjectPose {
  std::string name;
  Eigen::Isometry3d pose;  ///< world; a jar's is the centre of its base
};

struct JarVerdict {
  std::string name;
  Eigen::Vector3d position{0, 0, 0};  ///< base centre, world
  double tilt_deg{0};                 ///< of its axis from vertical
  bool on_surface{false};             ///< its base centre over the surface's top, at its height
  bool upright{false};                ///< tilt under 10 degrees
  bool apart{false};                  ///< further than two radii from every other jar
  bool placed() const { return on_surface && upright && apart; }
};

struct MissionVerdict {
  std::vector<JarVerdict> jars;
  int placed{0};
  bool success{false};  ///< every jar placed
};

/// @throws std::invalid_argument if a jar of the world has no pose.
MissionVerdict judge(const sim::World& world, const std::vector<ObjectPose>& objects);

/// Watches every object over a run for moves the robot was not allowed to
/// make: an object moves with the robot only while the robot carries it.
/// Each object is compared with where it stood when the run began, or
/// where the robot last let it go, for as long as it is not carried.
class MotionWatch {
 public:
  struct Moved {
    std::string name;
    double moved_m{0};   ///< largest distance of its base centre from where it stood
    double tilt_deg{0};  ///< largest angle of its up axis from where it stood
  };
  /// One ground-truth sample: every object's pose, and the one the
  /// gripper holds ("" if none).
  void add(const std::vector<ObjectPose>& objects, const std::string& held);
  /// The objects that moved more than `max_move_m` or tipped more than
  /// `max_tilt_deg` while not carried, in the order first seen.
  std::vector<Moved> moved(double max_move_m = 0.02, double max_tilt_deg = 10) const;
  /// Whether `name` was in the gripper at some sample.
  bool carried(const std::string& name) const;

 private:
  struct Track {
    std::string name;
    std::optional<Eigen::Isometry3d> reference;  ///< empty while carried
    bool carried{false};
    Moved worst;
  };
  std::vector<Track> tracks_;
};

/// Why a run failed, for people and for the batch's histogram: `reason` is
/// one of "jar_not_placed", "contact", "object_moved", "time_limit".
struct Failure {
  std::string reason;
  std::string detail;
};

/// A robot contact as the simulator reported it (sim/contacts).
struct ContactRecord {
  double time_s{0};
  std::string robot_part, other;
  Eigen::Vector3d where{Eigen::Vector3d::Zero()};
  bool robot_still{false};  ///< the robot stood still just before (StillWatch)
};

/// Whether the robot stood still, base and joints, over a span of a run.
class StillWatch {
 public:
  /// The base's pose (x, y, yaw; world, m and rad) at `t` s.
  void add_base(double t, const Eigen::Vector3d& pose);
  /// The joints' positions at `t` s, in one order over the run.
  void add_joints(double t, const std::vector<double>& positions);
  /// Whether over the `window` s up to `t` the base moved less than
  /// `tolerance_m` and turned, and every joint moved, less than
  /// `tolerance_rad` (a joint's m count as rad), with a sample of each
  /// before the window began (else nothing says it stood still).
  bool still(double t, double window = 0.5, double tolerance_m = 0.005, double tolerance_rad = 0.01) const;

 private:
  std::vector<std::pair<double, Eigen::Vector3d>> base_;
  std::vector<std::pair<double, std::vector<double>>> joints_;
};

/// The motion of the world that pushes the chair `other` (a chair's part:
/// `<chair>_seat`, ...) at `t` s, from its start until `linger` s after
/// it ends; nothing if none does.
const sim::Motion* pushing(const sim::World& world, const std::string& other, double t, double linger = 0.5);

/// Every reason the run failed, the jars first: a run succeeds only with
/// every jar placed, no contact and nothing moved that the robot did not
/// carry, within the time limit. `contacts` counts all the simulator saw;
/// `reported` holds those whose details arrived. A contact that a pushed
/// chair made with the robot standing still is told apart from one the
/// robot made ("struck_while_still", not "contact"): still a failure,
/// since the robot could have got out of the way.
std::vector<Failure> failures(const MissionVerdict& verdict, const sim::World& world, unsigned contacts,
                              const std::vector<ContactRecord>& reported, const std::vector<MotionWatch::Moved>& moved,
                              bool time_limit_passed, double time_limit_s);

/// A lower bound, from the world file alone, on the time any robot of this
/// description needs to carry every jar to the placement surface: the
/// shortest order of the straight lines from the start to each jar and on
/// to the surface, each shortened by the arm's reach, at the base's top
/// speed; plus, per jar, the fingers closing from open onto it and opening
/// again at their speed limit. Straight lines ignore the furniture and the
/// arm may do anything else while the base drives, so the bound holds for
/// every robot of this description; the batch evaluation derives its time
/// limit from it.
double lower_bound_before_run(const sim::World& world, const robot::RobotDescription& robot);

/// The farthest the gripper's grasp frame gets from the base's centre
/// line, over the joint limits (m): from the forward kinematics at a
/// seeded sample of configurations, rounded up by 5 cm.
double horizontal_reach(const robot::RobotDescription& robot);

/// The least time in which the joints could have gone from `before` to
/// `after` (positions of the joints `names`, rad or m): the slowest joint at
/// its speed limit. Joints the robot has no speed limit for are left out.
/// Summed over a run's joint states, a lower bound for its arm motions.
double least_joint_motion_time(const robot::RobotDescription& robot, const std::vector<std::string>& names,
                               const std::vector<double>& before, const std::vector<double>& after);

}  // namespace tiago::eval
