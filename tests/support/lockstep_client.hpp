#pragma once
/// @file
/// A synchronous lockstep participant for tests and benchmarks: for each
/// clock tick of tiago_sim it lets a control function send commands, then
/// acknowledges the tick. It sees what a robot service would (clock, gps,
/// compass) plus the ground truth.

#include "common/dds/sim_clock.hpp"

#include <functional>
#include <string>

namespace tiago::test {

class LockstepClient {
 public:
  LockstepClient(int domain, const std::string& name = "lockstep_client")
      : name_(name),
        node_(name, dds::NodeOptions{"shm", domain}),
        clock_(node_.latest<rosgraph_msgs::msg::Clock>("clock", dds::Qos::reliable())),
        gps_(node_.latest<geometry_msgs::msg::PointStamped>("gps", dds::Qos::sensor())),
        compass_(node_.latest<tiago_msgs::msg::Compass>("compass", dds::Qos::sensor())),
        truth_(node_.latest<tiago_msgs::msg::GroundTruth>("sim/ground_truth", dds::Qos::reliable(5))),
        wheels_(node_.publisher<tiago_msgs::msg::WheelSpeeds>("cmd/wheels", dds::Qos::reliable())),
        joints_(node_.publisher<tiago_msgs::msg::JointCommand>("cmd/joints", dds::Qos::reliable())),
        ack_(node_.publisher<tiago_msgs::msg::ClockAck>("clock_ack", dds::Qos::reliable(50))) {}

  /// Runs ticks until the clock reaches `until` (s); false if the clock
  /// stalls for 5 s. `control` runs once per distinct time (the simulator
  /// repeats time 0 while it waits for its participants). The tick that
  /// reaches `until` is left unanswered, and the simulator waits there for
  /// the next run (or leave()).
  bool run(double until, const std::function<void(double t)>& control) {
    while (true) {
      if (!pending_) {
        if (!clock_->wait_for(seen_ + 1, std::chrono::seconds(5))) return false;
        seen_ = clock_->count();
        pending_ = clock_->get()->clock();
      }
      const auto c = *pending_;
      const double t = to_seconds(dds::from_msg(c));
      if (t >= until) return true;
      if (dds::from_msg(c) != last_) control(t);
      last_ = dds::from_msg(c);
      tiago_msgs::msg::ClockAck a;
      a.participant(name_);
      a.stamp(c);
      ack_->publish(a);
      pending_.reset();
    }
  }

  /// Tells the simulator to stop waiting for this participant.
  void leave() {
    tiago_msgs::msg::ClockAck a;
    a.participant(name_);
    a.leaving(true);
    ack_->publish(a);
  }

  void wheels(double left, double right) {
    tiago_msgs::msg::WheelSpeeds w;
    w.left(left);
    w.right(right);
    wheels_->publish(w);
  }
  void joints(const std::vector<std::string>& names, const std::vector<double>& positions) {
    tiago_msgs::msg::JointCommand j;
    j.name(names);
    j.position(positions);
    joints_->publish(j);
  }
  double x() const { return gps_->get() ? gps_->get()->point().x() : 0.0; }
  double yaw() const { return compass_->get() ? compass_->get()->yaw() : 0.0; }
  std::optional<tiago_msgs::msg::GroundTruth> truth() const { return truth_->get(); }

 private:
  std::string name_;
  dds::Node node_;
  Nanos last_{-1};
  std::uint64_t seen_{0};  ///< clock samples taken so far
  std::optional<builtin_interfaces::msg::Time> pending_;  ///< the tick not yet answered
  std::unique_ptr<dds::Latest<rosgraph_msgs::msg::Clock>> clock_;
  std::unique_ptr<dds::Latest<geometry_msgs::msg::PointStamped>> gps_;
  std::unique_ptr<dds::Latest<tiago_msgs::msg::Compass>> compass_;
  std::unique_ptr<dds::Latest<tiago_msgs::msg::GroundTruth>> truth_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::WheelSpeeds>> wheels_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::JointCommand>> joints_;
  std::unique_ptr<dds::Publisher<tiago_msgs::msg::ClockAck>> ack_;
};

}  // namespace tiago::test
