// tiago_sim in its own process, driven through DDS in lockstep by this
// test acting as a synchronous participant: the test sees only what a
// robot service would (clock, gps, compass) plus the ground truth.
#include "common/dds/sim_clock.hpp"
#include "tests/support/lockstep_client.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

namespace tiago::dds {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;
using test::eventually;
using test::LockstepClient;


ChildProcess start_sim(int domain, const std::string& log, double duration) {
  return ChildProcess({TIAGO_SIM, "--wait-for", "1", "--no-camera", "--duration", std::to_string(duration)},
                      test::dds_env(domain), log);
}

TEST(SimProcess, BaseDrivesOneMetreAndTurnsNinetyDegreesOnCommand) {
  const int domain = test::test_domain(30);
  const auto log = test::temp_log("drive");
  ChildProcess sim = start_sim(domain, log, 60);
  LockstepClient client(domain);
  // Proportional control on GPS, then on the compass.
  ASSERT_TRUE(client.run(6.0, [&](double) {
    const double w = std::clamp(25.0 * (1.0 - client.x()), -6.0, 6.0);
    client.wheels(w, w);
  })) << test::read_file(log);
  EXPECT_NEAR(client.x(), 1.0, 0.02);
  ASSERT_TRUE(client.run(12.0, [&](double) {
    const double w = std::clamp(8.0 * (M_PI / 2 - client.yaw()), -4.0, 4.0);
    client.wheels(-w, w);
  })) << test::read_file(log);
  EXPECT_NEAR(client.yaw(), M_PI / 2, 2 * M_PI / 180);
  ASSERT_TRUE(eventually([&] { return client.truth().has_value(); }, 2s));
  const auto& robot = client.truth()->robot();
  EXPECT_NEAR(robot.position().x(), 1.0, 0.02) << "ground truth agrees with the GPS";
  EXPECT_EQ(client.truth()->collisions(), 0u);
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0)) << test::read_file(log);
}

TEST(SimProcess, BadCommandIsRejectedWithAReasonAndTheSimulatorKeepsRunning) {
  const int domain = test::test_domain(31);
  const auto log = test::temp_log("bad");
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
  const auto text = test::read_file(log);
  EXPECT_NE(text.find("rejected cmd/joints: arm_1_joint: target nan is not finite"), std::string::npos) << text;
  EXPECT_NE(text.find("rejected cmd/joints: unknown joint 'elbow_joint'"), std::string::npos) << text;
  EXPECT_NE(text.find("rejected cmd/wheels"), std::string::npos) << text;
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0));
}

TEST(SimProcess, AWheelBurstIsNotDrivenOnOnceItsCommandIsOlderThanTheTimeout) {
  // A client that commands full speed for 0.2 s and then falls silent, as
  // one that crashed would: the base stops after sim.yaml's 0.25 s, where
  // before it drove on into the counter, 1.2 m away.
  const int domain = test::test_domain(35);
  const auto log = test::temp_log("expire");
  ChildProcess sim = start_sim(domain, log, 60);
  LockstepClient client(domain);
  ASSERT_TRUE(client.run(3.0, [&](double t) {
    if (t < 0.2) client.wheels(10.15, 10.15);
  })) << test::read_file(log);
  ASSERT_TRUE(eventually([&] { return client.truth().has_value(); }, 2s));
  const auto truth = *client.truth();
  EXPECT_GT(truth.robot().position().x(), 0.05) << "the burst drove";
  EXPECT_LT(truth.robot().position().x(), 0.3) << test::read_file(log);
  EXPECT_EQ(truth.collisions(), 0u);
  const auto text = test::read_file(log);
  EXPECT_NE(text.find("more than the 0.25 s timeout: the base stops"), std::string::npos) << text;
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0));
}

TEST(SimProcess, AWriterWithRos2sDefaultQosDrivesTheBase) {
  // What a ROS 2 node's publisher offers by default: reliable, volatile,
  // keep last 10, automatic liveliness with an infinite lease. Our readers
  // once demanded a 1 s lease, and such a writer never matched.
  const int domain = test::test_domain(36);
  const auto log = test::temp_log("ros2_qos");
  ChildProcess sim({TIAGO_SIM, "--mode", "realtime", "--no-camera", "--duration", "60"}, test::dds_env(domain), log);
  Node node("ros2_like", NodeOptions{"shm", domain});
  auto truth = node.latest<tiago_msgs::msg::GroundTruth>("sim/ground_truth", Qos::reliable(5));
  namespace fdds = eprosima::fastdds::dds;
  auto& p = *node.shared();
  auto* topic = p.topic("rt/cmd/wheels", fdds::TypeSupport(new TypeSupport<tiago_msgs::msg::WheelSpeeds>::type()));
  fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 10;
  q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
  fdds::DataWriter* writer = p.publisher()->create_datawriter(topic, q);
  ASSERT_NE(writer, nullptr);
  ASSERT_TRUE(eventually(
      [&] {
        fdds::PublicationMatchedStatus status;
        writer->get_publication_matched_status(status);
        return status.current_count > 0;
      },
      10s))
      << "the simulator's reader does not match a writer with ROS 2's default QoS\n"
      << test::read_file(log);
  tiago_msgs::msg::WheelSpeeds w;
  w.left(5.0);
  w.right(5.0);
  for (int i = 0; i < 20; ++i) {  // 1 s at 20 Hz
    writer->write(&w);
    std::this_thread::sleep_for(50ms);
  }
  p.publisher()->delete_datawriter(writer);
  ASSERT_TRUE(eventually([&] { return truth->get() && truth->get()->robot().position().x() > 0.2; }, 5s))
      << test::read_file(log);
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0));
}

TEST(SimProcess, AParticipantThatFallsSilentIsDroppedAndTimeGoesOn) {
  const int domain = test::test_domain(33);
  const auto log = test::temp_log("silent");
  // A generous timeout, so that a test thread slowed by a loaded machine
  // still looks while the simulator waits.
  const auto config = test::temp_log("silent_config");
  std::ofstream(config) << "ack_timeout: 4.0\n";
  ChildProcess sim({TIAGO_SIM, "--config", config, "--wait-for", "1", "--no-camera", "--duration", "60"},
                   test::dds_env(domain), log);
  Node watcher("watcher", NodeOptions{"shm", domain});
  auto clock = watcher.latest<rosgraph_msgs::msg::Clock>("clock", Qos::reliable());
  // The quitter stays alive but says nothing more after 0.5 s: the
  // simulator waits for it, then drops it.
  LockstepClient quitter(domain, "quitter");
  ASSERT_TRUE(quitter.run(0.5, [](double) {}));
  auto now = [&] { return clock->get() ? from_msg(clock->get()->clock()) : Nanos{-1}; };
  ASSERT_TRUE(eventually([&] { return now() >= 500ms; }, 5s));
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(now(), 500ms) << "lockstep waits for every participant";
  ASSERT_TRUE(eventually([&] { return now() > 1s; }, 15s)) << "time stopped for good: " << test::read_file(log);
  EXPECT_NE(test::read_file(log).find("'quitter' sent no acknowledgement for 4 s: dropped from lockstep"),
            std::string::npos);
  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0));
}

/// Width and height from a PNG's header, or (0, 0) if it is not a PNG.
std::pair<unsigned, unsigned> png_size(const std::string& path) {
  const std::string b = test::read_file(path);
  if (b.size() < 24 || b.compare(1, 3, "PNG") != 0) return {0, 0};
  auto be32 = [&](std::size_t at) {
    unsigned v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(b[at + i]);
    return v;
  };
  return {be32(16), be32(20)};
}

TEST(SimProcess, SnapshotsShowTheRoomFromAboveAndWhatTheHeadCameraSees) {
  const auto dir = std::filesystem::temp_directory_path() / ("tiago_snapshots_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  ChildProcess sim({TIAGO_SIM, "--duration", "0.2", "--snapshots", dir.string()},
                   test::dds_env(test::test_domain(34)), test::temp_log("snapshots"));
  ASSERT_EQ(sim.wait(30s), std::optional<int>(0)) << test::read_file(test::temp_log("snapshots"));
  for (const char* when : {"start", "end"}) {
    // The kitchen's bounds, 5.0 x 6.15 m, at 1 cm a pixel.
    EXPECT_EQ(png_size((dir / (std::string("top_down_") + when + ".png")).string()),
              std::make_pair(500u, 615u));
    EXPECT_EQ(png_size((dir / (std::string("head_camera_") + when + ".png")).string()),
              std::make_pair(320u, 240u));
  }
  std::filesystem::remove_all(dir);
}

/// The ground truth after a fixed command script (by tick, not by time).
std::vector<double> scripted_run(int domain, const std::string& name) {
  const auto log = test::temp_log(name);
  ChildProcess sim = start_sim(domain, log, 60);
  LockstepClient client(domain);
  int tick = 0;
  client.run(4.0, [&](double) {
    ++tick;
    // Every tick, as navigation commands: a command expires after 0.25 s.
    if (tick < 80) client.wheels(6, 6);
    else if (tick < 200) client.wheels(2, 5);
    else client.wheels(-3, 3);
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
