#pragma once
/// @file
/// tiago_sim's DDS adapter: publishes the clock, the sensors and the ground
/// truth of a Simulation, applies the commands it receives, and keeps time
/// by the clock contract (DESIGN.md).
///
/// Lockstep: at each control period the node publishes `clock` (and the
/// sensors due), then waits until every synchronous participant has
/// acknowledged that time on `clock_ack`, then applies the commands that
/// arrived and advances one period. A participant becomes synchronous with
/// its first acknowledgement and leaves with `leaving = true`, or is dropped
/// with a warning when it stays silent for `ack_timeout` of wall time.
/// Realtime: the same loop paced by the wall clock times a real-time factor.
///
/// Repeatability in lockstep rests on a participant publishing its commands
/// for a tick before its acknowledgement of that tick: the simulator applies
/// what has arrived once all acknowledgements are in. Samples of one
/// participant's writers over shared memory arrive in the order written
/// (the lockstep test checks that two runs are bit-identical); a command
/// that arrives late is applied at the next tick.

#include "common/clock.hpp"
#include "common/dds/types.hpp"
#include "simulator/simulation.hpp"

#include <atomic>
#include <map>
#include <mutex>

namespace tiago::sim {

struct SimNodeConfig {
  std::string world;                 ///< world file; empty: deploy/worlds/kitchen.yaml
  std::string robot;                 ///< robot file; empty: deploy/robots/tiago.yaml
  std::string mode{"lockstep"};      ///< lockstep or realtime
  double control_period{0.01};       ///< s of simulation time per step
  double real_time_factor{1.0};      ///< realtime mode: simulated s per wall s
  double ack_timeout{10.0};          ///< s of wall time a silent participant holds the clock before it is dropped
  double duration{0.0};              ///< s of simulation time to run, 0 = until stopped
  int wait_for{0};                   ///< lockstep: synchronous participants to wait for before time starts
  double wait_timeout{30.0};         ///< s of wall time to wait for them
  bool camera{true};                 ///< render and publish the head camera
  std::string sensor_noise{"world"};  ///< world | on | off: seeded sensor noise (the robot file's figures)
  double lidar_noise{0.0};           ///< m, Gaussian; when > 0 the lidar's noise, whatever sensor_noise says
  unsigned seed{1};
  double command_timeout{0.25};      ///< s of simulation time: an older wheel command stops the base; 0: never
  std::string snapshot_dir;          ///< write spectator and camera PNGs at start and end here
  bool stop_on_leave{false};         ///< lockstep: stop as soon as a participant leaves (the run's driver
                                     ///< is done); with it holding its last tick, the end is repeatable

  template <class V> void visit(V& v);
};

/// Counters for the benchmark and the log.
struct SimStats {
  std::uint64_t steps{0};
  double physics_s{0}, lidar_s{0}, camera_s{0}, publish_s{0}, commands_s{0}, wait_s{0};  ///< wall time spent in each
  std::uint64_t rejected_commands{0};
  std::uint64_t dropped_participants{0};
};

class SimNode {
 public:
  /// @throws tiago::config::ConfigError for a bad world or robot file.
  SimNode(dds::Node& node, const SimNodeConfig& config);

  /// Runs until shutdown is requested or the configured duration is over.
  void run();

  const Simulation& simulation() const { return sim_; }
  const SimStats& stats() const { return stats_; }
  /// Synchronous participants right now.
  std::size_t synchronous_participants() const;
  /// True once a participant left with stop_on_leave set.
  bool stopping() const;

 private:
  /// Publishes what is due at this tick: the scan (and with it the ground
  /// truth) when `lidar_due`, the ground truth also when `truth_due`.
  void publish_tick(bool lidar_due, bool camera_due, bool truth_due = false);
  bool wait_for_acks(Nanos stamp);
  void apply_commands();
  void on_ack(const tiago_msgs::msg::ClockAck& ack);
  void write_snapshots(const std::string& when);

  dds::Node& node_;
  SimNodeConfig config_;
  Simulation sim_;
  SimStats stats_;
  std::string frame_prefix_;

  std::unique_ptr<dds::Publisher<rosgraph_msgs::msg::Clock>> clock_pub_;
  std::unique_ptr<dds::Publisher<sensor_msgs::msg::LaserScan>> scan_pub_;
  std::unique_ptr<dds::Publisher<geometry_msgs::msg::PointStamped>> gps_pub_;
  std::unique_ptr<dds::Publisher<nav_msgs::msg::Odometry>> odom_pub_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::Compass>> compass_pub_;
  std::unique_ptr<dds::Publisher<sensor_msgs::msg::JointState>> joints_pub_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::GripperState>> gripper_pub_;
  std::unique_ptr<dds::Publisher<sensor_msgs::msg::Image>> rgb_pub_, depth_pub_;
  std::unique_ptr<dds::Publisher<sensor_msgs::msg::CameraInfo>> info_pub_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::GroundTruth>> truth_pub_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::Contacts>> contacts_pub_;
  std::size_t contacts_published_{0};

  mutable std::mutex mutex_;  ///< guards the pending commands and the participants
  bool stop_{false};          ///< a participant left with stop_on_leave set (under mutex_)
  std::condition_variable acked_;
  std::optional<tiago_msgs::msg::WheelSpeeds> wheels_;
  std::vector<tiago_msgs::msg::JointCommand> joint_cmds_;
  std::optional<tiago_msgs::msg::GripperCommand> gripper_cmd_;
  struct Participant {
    Nanos acked{-1};
    std::chrono::steady_clock::time_point last_heard;
  };
  std::map<std::string, Participant> participants_;

  std::unique_ptr<dds::Subscriber<tiago_msgs::msg::WheelSpeeds>> wheels_sub_;
  std::unique_ptr<dds::Subscriber<tiago_msgs::msg::JointCommand>> joints_sub_;
  std::unique_ptr<dds::Subscriber<tiago_msgs::msg::GripperCommand>> gripper_sub_;
  std::unique_ptr<dds::Subscriber<tiago_msgs::msg::ClockAck>> ack_sub_;

  static constexpr std::size_t kMaxPlannedPaths = 500;
  std::mutex paths_mutex_;
  std::vector<std::vector<Eigen::Vector2d>> planned_;  ///< under paths_mutex_
  std::unique_ptr<dds::Subscriber<nav_msgs::msg::Path>> path_sub_;
};

/// Loads a SimNodeConfig from YAML (empty path: the defaults).
/// @throws tiago::config::ConfigError
SimNodeConfig load_sim_config(const std::string& path);
/// The simulation's options from the settings: sensor noise from the world
/// file unless the settings say on or off.
SimulationOptions options_of(const SimNodeConfig& config);

}  // namespace tiago::sim
