#pragma once
/// @file
/// tiago_manipulation's DDS adapter: serves `manipulate` (named pose,
/// reach, grasp, place, release) by running a Task on each control tick
/// from joint_states and gripper/state, and sending cmd/joints and
/// cmd/gripper. World targets are put in base_link with the robot's own
/// pose (gps, compass).

#include "common/dds/action.hpp"
#include "common/dds/lockstep.hpp"
#include "common/dds/node.hpp"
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
  void start_locked(const tiago_msgs::msg::ManipulateGoal& g);
  void finish_locked(std::uint16_t code, const std::string& message);
  std::optional<ArmState> state_locked() const;

  ManipulationConfig config_;
  robot::Kinematics kinematics_;
  IkSolver ik_;
  std::atomic<bool> ready_{false};
  mutable std::mutex mutex_;
  std::optional<sensor_msgs::msg::JointState> joints_;
  std::optional<tiago_msgs::msg::GripperState> gripper_;
  std::optional<geometry_msgs::msg::PointStamped> gps_;
  std::optional<tiago_msgs::msg::Compass> compass_;
  std::vector<tiago_msgs::msg::ManipulateGoal> goals_;
  std::vector<tiago_msgs::msg::GoalId> cancels_;
  std::unique_ptr<Active> active_;
  std::uint64_t served_{0};
  std::unique_ptr<dds::LockstepParticipant> lockstep_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::JointCommand>> joints_pub_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::GripperCommand>> gripper_pub_;
  std::unique_ptr<dds::Subscriber<sensor_msgs::msg::JointState>> joints_sub_;
  std::unique_ptr<dds::Subscriber<tiago_msgs::msg::GripperState>> gripper_sub_;
  std::unique_ptr<dds::Subscriber<geometry_msgs::msg::PointStamped>> gps_sub_;
  std::unique_ptr<dds::Subscriber<tiago_msgs::msg::Compass>> compass_sub_;
  std::unique_ptr<dds::ManipulateServer> server_;
};

}  // namespace tiago::manipulation
