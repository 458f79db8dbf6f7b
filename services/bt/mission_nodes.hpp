#pragma once
/// @file
/// The mission's action nodes: each calls a service through its request
/// (navigate, manipulate) or reads a topic (detections, the pose), and a
/// running request is cancelled when the tree halts its node. The DDS
/// adapter of the behaviour tree; the engine itself knows nothing of DDS.
///
/// A request whose server went away while serving it (SERVER_LOST: its
/// process died) is sent again, up to twice, by Navigate, TurnTo and
/// ArmPose, which end in the same state from wherever they start; the
/// others fail, and the tree decides.
///
/// Nodes (ports in brackets; positions are "x;y" or "x;y;z", world frame):
/// - Navigate [goal: x;y or x;y;yaw] plans to the goal and drives there.
/// - TurnTo [yaw], DriveStraight [distance: m, negative backs up].
/// - ArmPose [pose: a named pose of the robot description].
/// - Grasp [target: x;y;z of the jar, label: what the hand then holds], Place [target: x;y;z of the spot on the surface],
///   Release (open the gripper where it is).
/// - Holding [label = any]: a jar (that one) is in the hand, as far as the
///   tree's own requests tell: a Grasp that succeeded fills the hand with
///   its label; a Place, a Release or a PutBack that succeeded empties it.
///   After a restart in the middle of a grasp, the fingers' forces tell.
/// - GripStand [out back_in: m]: how far to drive straight to stand again
///   where the jar in the hand was gripped; fails if none is held, or the
///   robot is no longer in line with that stand (see kGripStandSlack).
///   PutBack: puts the jar in the hand back where it stood when it was
///   gripped, from where the robot stands; fails if the hand is empty.
/// - FindJar [label, min_sightings=3, timeout=5 s; out jar: x;y;z]: waits for a
///   detection of that label seen often enough.
/// - Explore, SearchJar, StandPoint, PlaceSpot: the choosing nodes, in
///   choice_nodes.cpp (where to explore, look, stand and put a jar down).
/// - Wait [seconds] (simulation time), Say [message]: a progress line.
/// - TargetCarried [target], TargetGivenUp [target] (target_tally.hpp): record
///   in the context's tally what became of each jar; tiago_bt reports it.
/// - MapKnown [min_known=0.5, wait=0.5 s]: after `wait`, succeeds if that
///   fraction of the newest map's cells is known, as when the mapping service
///   loaded a saved map; the trees map the room if not. A map saved after
///   mapping the kitchen is 65 % known (its rectangle holds space behind
///   the walls), a fresh start's map after 0.5 s 29 %.

#include "common/dds/action.hpp"
#include "common/dds/lockstep.hpp"
#include "common/dds/pose_source.hpp"
#include "common/dds/stamped_history.hpp"
#include "common/places/places.hpp"
#include "services/bt/checkpoint.hpp"
#include "services/bt/factory.hpp"
#include "services/bt/target_tally.hpp"
#include "services/manipulation/task.hpp"

namespace tiago::bt {

/// What the mission's nodes reach the robot through.
struct MissionContext {
  dds::LockstepParticipant* lockstep{nullptr};
  dds::NavigateClient* navigate{nullptr};
  dds::ManipulateClient* manipulate{nullptr};
  // The topics, read through settled() and position() so that a run's
  // choices do not hang on which message DDS delivered by this tick.
  dds::History<tiago_msgs::msg::Detections>* detections{nullptr};
  const dds::PoseSource* pose{nullptr};
  dds::History<nav_msgs::msg::OccupancyGrid>* map{nullptr};
  dds::History<nav_msgs::msg::OccupancyGrid>* cspace{nullptr};
  dds::History<nav_msgs::msg::OccupancyGrid>* height_map{nullptr};  ///< perception's, cm a cell
  Nanos now{0};  ///< the tick being served
  /// The newest message of `topic` stamped dds::kSettled before this tick.
  template <class T> std::optional<T> settled(const dds::History<T>* topic) const {
    return topic ? topic->settled(now) : std::nullopt;
  }
  /// The robot's position two control periods before this tick (the
  /// simulator sends a tick's pose before its clock; two periods leave DDS
  /// room), if known.
  std::optional<Eigen::Vector2d> position() const;
  TargetTally targets;  ///< the jars carried and given up, for the end of the run
  /// What the choosing nodes (choice_nodes.hpp) reason with.
  const places::Places* places{nullptr};
  const manipulation::IkSolver* ik{nullptr};  ///< the manipulation service's IK, on the same robot file
  const manipulation::ArmModel* arm{nullptr};  ///< the arm as the manipulation service checks it
  manipulation::TaskConfig task;              ///< the manipulation service's defaults
  double jar_height{0.115};                   ///< m
  std::vector<Eigen::Vector2d> placed;        ///< spots jars were placed on in this run
  /// The jar in the hand, if one is.
  struct Held {
    std::string label;
    std::vector<double> base;               ///< x;y;z where its base stood, world frame
    std::optional<robot::PlanarPose> robot;  ///< where the robot stood when it gripped it
  };
  std::optional<Held> held;
  /// The jar of the Grasp under way, if one is.
  std::optional<Held> grasping;
  /// After a restart in the middle of a grasp (resume): the jar the grasp
  /// was for, held if the fingers squeeze it when Holding next asks.
  std::optional<Held> maybe_held;
  dds::History<tiago_msgs::msg::GripperState>* gripper{nullptr};
  /// The robot's pose two control periods before this tick, if known (see position()).
  std::optional<robot::PlanarPose> robot_pose() const;
};

/// How far off the line of its heading through the stand it gripped from
/// the robot may be for GripStand to drive it back (a back-up that was
/// stopped keeps to its line).
struct GripStandSlack {
  double sideways{0.03};  ///< m
  double heading{0.09};   ///< rad
  double along{0.3};      ///< m
};

/// "t = 12.3 s" of the context's tick, for progress lines.
std::string stamp(const MissionContext& c);

/// A jar's centre from a detection: on a surface of the places file it
/// stands on the top, so its centre is half its height above it (the
/// camera's estimate of the height is biased by what part it sees: the lid
/// from above, the front from the side); elsewhere the detection's.
std::vector<double> jar_centre(const MissionContext& c, double x, double y, double z);

/// The ports' "x;y[;z]" lists, checked for their size.
std::vector<double> sized(const Node& n, const std::string& port, const std::vector<double>& v, std::size_t lo,
                          std::size_t hi);

/// The distance to drive straight from `now` (negative backs up) to stand
/// where the robot `gripped` a jar, or none if `now` is not in line with it
/// within `slack`.
std::optional<double> grip_stand(const robot::PlanarPose& now, const robot::PlanarPose& gripped,
                                 const GripStandSlack& slack);

/// The fraction of the map's cells that are known (free or occupied).
double known_fraction(const nav_msgs::msg::OccupancyGrid& map);

/// What a restarted tiago_bt needs of this mission (see checkpoint.hpp).
Checkpoint checkpoint_of(const MissionContext& c);
/// Takes up the mission where `saved` left it.
void resume(MissionContext& c, const Checkpoint& saved);

/// Registers every mission node on `factory`, the choosing ones too;
/// `context` must outlive the trees.
void register_mission_nodes(Factory& factory, MissionContext& context);

/// Explore, SearchJar, StandPoint, PlaceSpot (choice_nodes.cpp).
void register_choice_nodes(Factory& factory, MissionContext& context);

}  // namespace tiago::bt
