#pragma once
/// @file
/// tiago_manipulation's DDS adapter: serves `manipulate` (named pose,
/// reach, grasp, place, release) by running a Task on each control tick
/// from joint_states and gripper/state, and sending cmd/joints and
/// cmd/gripper. World targets are put in base_link with the robot's own
/// pose (odom, gps and compass filtered). Each request's moves are checked
/// against the scene the robot knows, built when the request starts from the places file,
/// the map, the camera's height map and the detections (the jar being grasped or
/// carried left out), and planned round it (task.hpp, MotionChecks). The
/// topics are read as they were dds::kSettled before the request's tick,
/// so that every lockstep run plans on the same scene.

#include "common/dds/action.hpp"
#include "common/dds/lockstep.hpp"
#include "common/dds/node.hpp"
#include "common/dds/pose_source.hpp"
#include "common/dds/stamped_history.hpp"
#include "common/places/places.hpp"
#include "services/manipulation/arm_scene.hpp"
#include "services/manipulation/task.hpp"

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>

namespace tiago::manipulation {

struct ManipulationConfig {
  TaskConfig task;
  double jar_height{0.115};  ///< m: a held jar's centre is half this above its base (place)
  std::string robot;         ///< robot description; empty: deploy/robots/tiago.yaml
  bool lockstep{true};
  std::string places;        ///< the room's surfaces; empty: deploy/places/kitchen.yaml
  bool check_motions{true};  ///< check and plan the arm's moves against the known scene
  bool use_height_map{true}; ///< add perception's height_map (what the camera saw) to the scene
  SceneConfig scene;
  JointPlannerConfig planner;
  int ik_candidates{32};
  double jar_radius{0.045};  ///< m: detected jars, and a held one
  double box_radius{0.04};   ///< m: a detected cereal box as a column (half its thickness; the height map has its faces)
  double box_height{0.30};   ///< m: a detected cereal box's height (its position is its middle)
  double target_match{0.05}; ///< m: the detection this close to a grasp's target is the jar grasped

  template <class V> void visit(V& v);
};

ManipulationConfig load_manipulation_config(const std::string& path);

class ManipulationNode {
 public:
  ManipulationNode(dds::Node& node, const ManipulationConfig& config);
  ~ManipulationNode();
  std::uint64_t goals_served() const;

 private:
  struct Active;
  void on_tick(Nanos t);
  void start_locked(const tiago_msgs::msg::ManipulateGoal& g, Nanos t);
  void finish_locked(std::uint16_t code, const std::string& message);
  std::optional<ArmState> state_locked() const;
  /// What the arm's moves are checked against. For a grasp, `target_label`
  /// names the jar taken (no obstacle); empty on entry, it becomes the
  /// detection nearest the target.
  ArmScene scene_locked(Nanos t, const Eigen::Vector3d& target, std::uint8_t action, bool holding,
                        const Eigen::Vector3d& grasp_point, std::string& target_label) const;
  /// Why a grasp's object_label cannot be honoured at `target`, if it cannot.
  std::optional<std::string> label_error_locked(Nanos t, const std::string& label, const Eigen::Vector3d& target) const;

  ManipulationConfig config_;
  robot::Kinematics kinematics_;
  IkSolver ik_;
  places::Places places_;
  ArmModel arm_model_;
  std::string held_label_;  ///< the label of the jar the last grasp took, until a place or a release
  /// Where each place this node made let a jar go (world, the surface
  /// point): an obstacle whether or not the camera has seen it there yet.
  std::vector<Eigen::Vector3d> placed_;
  std::vector<std::string> carried_away_;  ///< the labels of the jars placed: their old tracks are gone
  /// What a request stopped mid-way (failed or preempted) left to do to
  /// take the arm out from beside a jar (Task::way_out), and the joints it
  /// was stopped at: the next request does it first, if the arm is still there.
  struct WayOut {
    std::vector<Step> steps;
    Eigen::VectorXd from;
  };
  WayOut way_out_;
  std::atomic<bool> ready_{false};
  mutable std::mutex mutex_;
  std::unique_ptr<Active> active_;
  std::uint64_t served_{0};
  std::unique_ptr<dds::LockstepParticipant> lockstep_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::JointCommand>> joints_pub_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::GripperCommand>> gripper_pub_;
  std::unique_ptr<dds::Latest<sensor_msgs::msg::JointState>> joints_;
  std::unique_ptr<dds::Latest<tiago_msgs::msg::GripperState>> gripper_;
  std::unique_ptr<dds::PoseSource> pose_source_;
  std::unique_ptr<dds::History<nav_msgs::msg::OccupancyGrid>> map_;
  std::unique_ptr<dds::History<tiago_msgs::msg::Detections>> detections_;
  std::unique_ptr<dds::History<nav_msgs::msg::OccupancyGrid>> height_map_;
  std::unique_ptr<dds::ManipulateLockstepServer> server_;
};

}  // namespace tiago::manipulation
