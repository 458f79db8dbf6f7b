#pragma once
/// @file
/// A manipulation request as a sequence of steps run tick by tick: joint
/// moves (every joint timed to arrive together, within its speed limit),
/// gripper moves with a force limit, and checks on the fingers' forces.
/// The builders turn a request (a named pose, a reach, a grasp, a place, a
/// release) into such a sequence with the IK; given the scene the robot
/// knows, they keep every move off it (configurations checked, straight
/// moves that would touch something replaced by a planned path). Cheap
/// enough (a few ms when the straight moves are free) for the behaviour
/// tree to ask "would this grasp work from here, at what cost" of
/// candidate base poses. Knows nothing of DDS.

#include "services/manipulation/ik.hpp"
#include "services/manipulation/joint_planner.hpp"
#include "services/manipulation/motion_check.hpp"

#include <optional>
#include <string>
#include <vector>

namespace tiago::manipulation {

/// What the robot reports each tick.
struct ArmState {
  Eigen::VectorXd q;              ///< every moving joint (Kinematics order)
  double left_finger{0}, right_finger{0};  ///< m open
  double left_force{0}, right_force{0};    ///< N squeezing
};

/// What to send this tick (nothing new when empty).
struct ArmCommand {
  std::optional<Eigen::VectorXd> joints;        ///< targets, every moving joint
  std::optional<Eigen::VectorXd> velocities;    ///< per joint, rad/s or m/s
  std::optional<double> gripper_position;       ///< m per finger
  double gripper_force{0};                      ///< N per finger
};

enum class TaskError { kOk, kUnreachable, kGraspFailed, kDropped, kTimeout, kUnknownPose, kInvalid };
const char* to_string(TaskError e);

struct TaskConfig {
  double joint_tolerance{0.01};      ///< rad (m for the torso): a move is done within this of its targets
  /// rad (m): the same for the slow moves round a jar (onto it, down onto
  /// a surface, back off it), whose fingers clear the jar by 5 mm: 0.01 rad
  /// at the shoulder is 6 mm at the fingers.
  double fine_tolerance{0.002};
  double speed_scale{0.8};           ///< of each joint's speed limit, for the slowest joint of a move
  double slow_scale{0.3};            ///< for the last few centimetres onto a jar or a table
  double move_timeout{15.0};         ///< s per move
  double grasp_force{14.0};          ///< N per finger when closing (the simulator's drive gives up to 16)
  double force_threshold{10.0};      ///< N per finger for a grasp to count (the robot file's)
  double closed_below{0.002};        ///< m: fingers this far closed hold nothing
  double close_time{1.0};            ///< s to close the fingers
  double open_position{0.045};       ///< m per finger
  double pre_grasp_distance{0.12};   ///< m back from the jar along the approach
  /// rad the gripper points down in a grasp and in a place (JarGraspConfig::
  /// pitch_rad; one value for both, so that a jar grasped upright is put
  /// down upright): the forearm clears a worktop's edge it crosses aslant
  double grasp_pitch{0.25};
  double lift{0.10};                 ///< m to lift a grasped jar
  /// m the base backs straight up after a grasp, the jar lifted (the
  /// behaviour tree's "back up", services/bt/trees/carry.xml): with checks,
  /// the arm and the jar are checked along it; 0: not checked.
  double back_up{0.2};
  /// When the back-up at `lift` would touch something (a jar grasped past
  /// another in front of it, whose top is 1.5 cm above the lifted jar's
  /// base), the lift is raised by lift_step up to lift_max (m).
  double lift_step{0.05};
  double lift_max{0.20};
  double place_above{0.012};         ///< m: a held jar's base is released this far above the surface
  double line_spacing{0.03};         ///< m between the IK solutions of the straight approach onto a jar
  /// m the fingers may stray from such a line between two of its solutions
  /// (less than the 5 mm they clear a jar by).
  double line_tolerance{0.003};
  /// A jar is round, so a grasp (or a place) may come at it from any side:
  /// it is tried with the gripper pointing from base_link's origin at the
  /// jar, then with that approach turned about the jar's vertical axis by
  /// +-approach_turn, +-2 approach_turn, ... up to approach_turns steps
  /// each way (rad; a count, 0: straight only). A turn moves the fingers
  /// round the jar, off a box that stands beside or behind it, and gives
  /// the arm another posture near the edge of its reach.
  double approach_turn{0.2};
  int approach_turns{2};
};

/// One step of a task.
struct Step {
  enum class Kind { kMove, kGripper, kCheckGrasp, kCheckHeld };
  Kind kind{Kind::kMove};
  std::string name;                  ///< for feedback and logs: "pre-grasp", "close", ...
  Eigen::VectorXd target;            ///< kMove
  double scale{0.5};                 ///< kMove: of each joint's speed limit
  bool fine{false};                  ///< kMove: done within fine_tolerance, not joint_tolerance
  double gripper_position{0};        ///< kGripper
  double duration{1.0};              ///< kGripper: s to wait
  /// How the arm leaves a task stopped in this step (cancelled, preempted
  /// or failed; Task::way_out).
  enum class Leave {
    kStop,  ///< where it is: nothing round it that it went in to
    kBack,  ///< back the way it came, to the start of this run of kBack steps (onto a jar, down onto a table)
    kOn,    ///< on through the rest of this run of kOn steps (the retreat off a jar let go)
  };
  Leave leave{Leave::kStop};
};

/// A running task.
class Task {
 public:
  Task(std::vector<Step> steps, const robot::Kinematics& kinematics, TaskConfig config);
  /// The command for this tick at time `t` (s) from the robot's state.
  ArmCommand update(const ArmState& state, double t);
  bool done() const { return index_ >= steps_.size() || error_ != TaskError::kOk; }
  TaskError error() const { return error_; }
  const std::string& message() const { return message_; }
  /// The step under way ("" when done), and the fraction of steps done.
  std::string phase() const;
  double progress() const;
  /// The steps that take the arm out of where this task, stopped now,
  /// left it: after a step that went in to something (Step::kBack) the
  /// gripper opens if it had begun to close, and the arm goes back slowly
  /// through the targets it came by; in a Step::kOn run, the rest of it;
  /// else none. Every step of the way out is kOn itself, so that a way
  /// out stopped in turn leaves by the rest of it. None once finished.
  std::vector<Step> way_out() const;

 private:
  void fail(TaskError e, std::string message);
  std::vector<Step> steps_;
  Eigen::VectorXd speed_limits_;
  TaskConfig config_;
  std::size_t index_{0};
  bool started_{false};
  double step_start_{0};
  TaskError error_{TaskError::kOk};
  std::string message_;
};

/// What the moves of a plan are checked against: the arm in the scene
/// from the base pose (the checker; its held object, if any, is what the
/// arm carries when the plan starts), and how to plan round a straight
/// move that would touch something.
struct MotionChecks {
  const ArmChecker& checker;
  JointPlannerConfig planner{};
  /// IK solutions tried for the poses of a grasp or a place: from the
  /// start, then from seeded random configurations; the first whose poses
  /// and slow straight moves are all free is kept.
  int ik_candidates{32};
  std::uint32_t seed{1};  ///< of the random IK seeds
  /// plan_grasp: the jar to grasp (world), which the checker's scene must
  /// not hold; checked with `target_margin` in the pre-grasp pose and on
  /// the way there (a joint-space move from afar sweeps the fingers past
  /// it), and left out from there on.
  std::optional<SceneObject> target{};
  double target_margin{0.01};  ///< m
  /// plan_grasp: the jar once held, checked in the lifted pose along the
  /// back-up (TaskConfig::back_up); without it the back-up is not checked.
  std::optional<HeldObject> grasped{};
};

/// The steps of each request, or why there are none. `start` is the
/// robot's joints now; targets are in base_link.
struct Plan {
  std::vector<Step> steps;
  TaskError error{TaskError::kOk};
  std::string message;
  /// The joint travel of every move, summed (Euclidean over the moving
  /// joints but the fingers, rad and m): the arm's cost of the plan.
  double cost{0};
  /// One line per straight move replaced by a planned path: "pre-grasp
  /// replanned round east_counter: 5 waypoints, 0.12 s".
  std::vector<std::string> replanned;
  double planning_seconds{0};  ///< wall time of the whole plan, s
};
/// Without `checks` the moves are straight and unchecked (as before the
/// scene existed); with them, see MotionChecks. A pose that touches the
/// scene, a slow straight move (onto the jar, the lift, down onto the
/// table, the retreat) that would, or a move that cannot be planned round
/// what it would touch, is kUnreachable with a message naming the link,
/// the obstacle and where.
Plan plan_named_pose(const robot::Kinematics& k, const std::string& pose, const Eigen::VectorXd& start,
                     const TaskConfig& c, const MotionChecks* checks = nullptr);
Plan plan_reach(const IkSolver& ik, const Eigen::Vector3d& target, const Eigen::VectorXd& start, const TaskConfig& c);
/// Open, to the pre-grasp pose, in slowly, close with the force limit,
/// check the forces, lift, check it is still held. With checks the jar
/// being grasped must not be in the checker's scene, and the checker's
/// held object is ignored (the hand is empty until the close; during the
/// lift the jar leaves the surface it stands on); with checks->grasped the
/// lifted arm and jar are checked along the back-up that follows, and the
/// lift raised when they would touch.
Plan plan_grasp(const IkSolver& ik, const Eigen::Vector3d& jar_centre, const Eigen::VectorXd& start,
                const TaskConfig& c, const MotionChecks* checks = nullptr);
/// Above the spot, down until the held jar's base is just above
/// `surface_point` (the jar's base centre when placed), open, back off.
/// `held_jar_centre_height`: the jar's centre above its base, m. With
/// checks, the checker's held object is carried down and left there.
Plan plan_place(const IkSolver& ik, const Eigen::Vector3d& surface_point, double held_jar_centre_height,
                const Eigen::VectorXd& start, const TaskConfig& c, const MotionChecks* checks = nullptr);
Plan plan_release(const TaskConfig& c);

/// For choosing where to stand (the behaviour tree, no DDS): plan_grasp of
/// the jar whose centre is `jar_centre` (world, m; its size `jar`) with the
/// base at `base`, checked against `scene` (which must not hold that jar)
/// and, on the way to the pre-grasp, against the jar. Success and
/// Plan::cost say whether and at what arm travel; a few ms when the
/// straight moves are free, up to the planner's time limit when not.
Plan plan_grasp_from(const IkSolver& ik, const ArmModel& model, const ArmScene& scene, const BasePose& base,
                     const Eigen::Vector3d& jar_centre, const HeldObject& jar, const Eigen::VectorXd& start,
                     const TaskConfig& c, const JointPlannerConfig& planner = {});
/// The same for plan_place of a held jar (`held`) onto `surface_point` (world, m).
Plan plan_place_from(const IkSolver& ik, const ArmModel& model, const ArmScene& scene, const BasePose& base,
                     const Eigen::Vector3d& surface_point, const HeldObject& held, const Eigen::VectorXd& start,
                     const TaskConfig& c, const JointPlannerConfig& planner = {});

}  // namespace tiago::manipulation
