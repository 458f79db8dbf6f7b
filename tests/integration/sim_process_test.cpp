// tiago_sim in its own process, driven through DDS in lockstep by this
// test acting as a synchronous participant: the test sees only what a
// robot service would (clock, gps, compass) plus the ground truth.
#include "common/dds/sim_clock.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#ifndef TIAGO_SIM
#error "TIAGO_SIM must name the simulator executable"
#endif

namespace tiago::dds {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;
using test::eventually;

std::string log_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("tiago_sim_" + name + "_" + std::to_string(::getpid()) + ".log"))
      .string();
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), {}};
}

/// A synchronous participant: for each clock tick it lets `control` send
/// commands, then acknowledges the tick.
class LockstepClient {
 public:
  explicit LockstepClient(int domain)
      : node_("lockstep_client", NodeOptions{"shm", domain}),
        clock_(node_.latest<rosgraph_msgs::msg::Clock>("clock", Qos::reliable())),
        gps_(node_.latest<geometry_msgs::msg::PointStamped>("gps", Qos::sensor())),
        compass_(node_.latest<tiago_msgs::msg::Compass>("compass", Qos::sensor())),
        truth_(node_.latest<tiago_msgs::msg::GroundTruth>("sim/ground_truth", Qos::reliable(5))),
        wheels_(node_.publisher<tiago_msgs::msg::WheelSpeeds>("cmd/wheels", Qos::reliable())),
        joints_(node_.publisher<tiago_msgs::msg::JointCommand>("cmd/joints", Qos::reliable())),
        ack_(node_.publisher<tiago_msgs::msg::ClockAck>("clock_ack", Qos::reliable(50))) {}

  /// Runs ticks until the clock reaches `until` (s); false on a stall.
  /// `control` runs once per distinct time (the simulator repeats time 0
  /// while it waits for its participants).
  bool run(double until, const std::function<void(double t)>& control) {
    std::uint64_t seen = clock_->count();
    while (true) {
      if (!clock_->wait_for(seen + 1, 5s)) return false;
      seen = clock_->count();
      const auto c = clock_->get()->clock();
      const double t = to_seconds(from_msg(c));
      if (t >= until) return true;
      if (from_msg(c) != last_) control(t);
      last_ = from_msg(c);
      tiago_msgs::msg::ClockAck a;
      a.participant("lockstep_client");
      a.stamp(c);
      ack_->publish(a);
    }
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
  Node node_;
  Nanos last_{-1};
  std::unique_ptr<Latest<rosgraph_msgs::msg::Clock>> clock_;
  std::unique_ptr<Latest<geometry_msgs::msg::PointStamped>> gps_;
  std::unique_ptr<Latest<tiago_msgs::msg::Compass>> compass_;
  std::unique_ptr<Latest<tiago_msgs::msg::GroundTruth>> truth_;
  std::unique_ptr<Publisher<tiago_msgs::msg::WheelSpeeds>> wheels_;
  std::unique_ptr<Publisher<tiago_msgs::msg::JointCommand>> joints_;
  std::unique_ptr<Publisher<tiago_msgs::msg::ClockAck>> ack_;
};

std::map<std::string, std::string> env_for(int domain) {
  return {{"TIAGO_DOMAIN_ID", std::to_string(domain)}, {"TIAGO_DDS_PROFILE", "shm"}, {"TIAGO_LOG_LEVEL", "info"}};
}

ChildProcess start_sim(int domain, const std::string& log, double duration) {
  return ChildProcess({TIAGO_SIM, "--wait-for", "1", "--no-camera", "--duration", std::to_string(duration)},
                      env_for(domain), log);
}

TEST(SimProcess, BaseDrivesOneMetreAndTurnsNinetyDegreesOnCommand) {
  const int domain = test::test_domain(30);
  const auto log = log_path("drive");
  ChildProcess sim = start_sim(domain, log, 60);
  LockstepClient client(domain);
  // Proportional control on GPS, then on the compass.
  ASSERT_TRUE(client.run(6.0, [&](double) {
    const double w = std::clamp(25.0 * (1.0 - client.x()), -6.0, 6.0);
    client.wheels(w, w);
  })) << read_file(log);
  EXPECT_NEAR(client.x(), 1.0, 0.02);
  ASSERT_TRUE(client.run(12.0, [&](double) {
    const double w = std::clamp(8.0 * (M_PI / 2 - client.yaw()), -4.0, 4.0);
    client.wheels(-w, w);
  })) << read_file(log);
  EXPECT_NEAR(client.yaw(), M_PI / 2, 2 * M_PI / 180);
  ASSERT_TRUE(eventually([&] { return client.truth().has_value(); }, 2s));
  const auto& robot = client.truth()->robot();
  EXPECT_NEAR(robot.position().x(), 1.0, 0.02) << "ground truth agrees with the GPS";
  EXPECT_EQ(client.truth()->collisions(), 0u);
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0)) << read_file(log);
}

TEST(SimProcess, BadCommandIsRejectedWithAReasonAndTheSimulatorKeepsRunning) {
  const int domain = test::test_domain(31);
  const auto log = log_path("bad");
  ChildProcess sim = start_sim(domain, log, 60);
  LockstepClient client(domain);
  ASSERT_TRUE(client.run(0.5, [&](double t) {
    if (t > 0.1 && t < 0.115) {
      client.joints({"arm_1_joint"}, {std::nan("")});
      client.joints({"elbow_joint"}, {0.1});
      client.wheels(INFINITY, 0);
    }
  }));
  ASSERT_TRUE(client.run(1.0, [](double) {})) << "the clock stopped after bad commands";
  EXPECT_TRUE(sim.running());
  const auto text = read_file(log);
  EXPECT_NE(text.find("rejected cmd/joints: arm_1_joint: target nan is not finite"), std::string::npos) << text;
  EXPECT_NE(text.find("rejected cmd/joints: unknown joint 'elbow_joint'"), std::string::npos) << text;
  EXPECT_NE(text.find("rejected cmd/wheels"), std::string::npos) << text;
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0));
}

/// The ground truth after a fixed command script (by tick, not by time).
std::vector<double> scripted_run(int domain, const std::string& name) {
  const auto log = log_path(name);
  ChildProcess sim = start_sim(domain, log, 60);
  LockstepClient client(domain);
  int tick = 0;
  client.run(4.0, [&](double) {
    ++tick;
    if (tick == 1) client.wheels(6, 6);
    if (tick == 80) client.wheels(2, 5);
    if (tick == 200) client.wheels(-3, 3);
    if (tick == 300) client.joints({"torso_lift_joint", "arm_1_joint"}, {0.2, 1.0});
  });
  std::vector<double> out;
  if (eventually([&] { return client.truth() && from_msg(client.truth()->header().stamp()) == 4s; }, 5s)) {
    const auto& r = client.truth()->robot();
    out = {r.position().x(), r.position().y(), r.orientation().z(), r.orientation().w(),
           to_seconds(from_msg(client.truth()->header().stamp()))};
  }
  sim.signal(SIGTERM);
  sim.wait(10s);
  return out;
}

TEST(SimProcess, LockstepGivesBitIdenticalGroundTruthTwice) {
  const auto a = scripted_run(test::test_domain(32), "det_a");
  const auto b = scripted_run(test::test_domain(32), "det_b");
  ASSERT_EQ(a.size(), 5u);
  EXPECT_GT(std::hypot(a[0], a[1]), 0.5) << "the script moved the robot";
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "component " << i;
}

}  // namespace
}  // namespace tiago::dds
