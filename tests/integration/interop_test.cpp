// Another vendor's program on the stack's topics: tiago_cyclone_peer, built
// with Cyclone DDS from the IDL in ROS 2's shape, reads the simulator's
// lidar and drives its base over the udp profile, with Cyclone's default
// writer QoS (ROS 2's: reliable, an infinite liveliness lease). This test
// watches the base through Fast DDS, as any robot service would. And
// tiago_topic, beside a writer it cannot read or a reader it cannot write
// to (XCDR2 only), says so.
#include "common/dds/node.hpp"
#include "common/dds/types.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <thread>

namespace tiago::dds {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;
using test::eventually;

/// The environment of a process of the test on `domain` over the udp profile.
std::map<std::string, std::string> udp_env(int domain) {
  auto env = test::dds_env(domain);
  env["TIAGO_DDS_PROFILE"] = "udp";
  return env;
}

TEST(Interop, ACycloneDdsProgramReadsTheScansAndDrivesTheBaseOverUdp) {
  const int domain = test::test_domain(38);
  const auto env = udp_env(domain);
  const auto sim_log = test::temp_log("interop_sim");
  ChildProcess sim({TIAGO_SIM, "--mode", "realtime", "--rtf", "1", "--no-camera", "--duration", "90"}, env, sim_log);

  Node node("interop_test", NodeOptions{"udp", domain});
  std::atomic<double> x{0};
  std::atomic<int> odoms{0};
  auto odom = node.subscribe<nav_msgs::msg::Odometry>("odom", Qos::sensor(), [&](const nav_msgs::msg::Odometry& o) {
    x = o.pose().pose().position().x();
    ++odoms;
  });
  ASSERT_TRUE(eventually([&] { return odoms.load() > 0; }, 20s)) << test::read_file(sim_log);
  const double start = x.load();

  const auto peer_log = test::temp_log("interop_cyclone");
  ChildProcess peer({TIAGO_CYCLONE_PEER, "--domain", std::to_string(domain), "--scans", "5", "--drive", "2", "--speed",
                     "4"},
                    env, peer_log);
  ASSERT_EQ(peer.wait(60s), std::optional<int>(0)) << test::read_file(peer_log) << test::read_file(sim_log);
  const auto said = test::read_file(peer_log);
  EXPECT_NE(said.find("cyclone_peer: 5 scans of 667 beams on rt/scan"), std::string::npos) << said;

  // 4 rad/s on 0.0985 m wheels for 2 s: about 0.8 m, less the start; then
  // the stop, which a reliable writer delivers.
  std::this_thread::sleep_for(500ms);
  const double stopped = x.load();
  EXPECT_GT(stopped - start, 0.4) << said << test::read_file(sim_log);
  std::this_thread::sleep_for(1s);
  EXPECT_NEAR(x.load(), stopped, 0.01) << "the base stopped on the Cyclone program's stop command";

  sim.signal(SIGTERM);
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0)) << test::read_file(sim_log);
}

TEST(Interop, TiagoTopicEchoNamesAWriterItCannotReadInsteadOfWaitingInSilence) {
  const int domain = test::test_domain(39);
  const auto env = udp_env(domain);
  const auto peer_log = test::temp_log("interop_xcdr2");
  ChildProcess peer({TIAGO_CYCLONE_PEER, "--domain", std::to_string(domain), "--scans", "0", "--xcdr2", "--drive",
                     "20", "--speed", "0"},
                    env, peer_log);
  const auto echo_log = test::temp_log("interop_echo");
  ChildProcess echo({TIAGO_TOPIC, "echo", "cmd/wheels", "--once", "--wait", "15"}, env, echo_log);
  EXPECT_EQ(echo.wait(20s), std::optional<int>(1)) << test::read_file(echo_log);
  EXPECT_NE(test::read_file(echo_log).find("the 1 publisher(s) of 'cmd/wheels' write XCDR2 only"), std::string::npos)
      << test::read_file(echo_log);
}

TEST(Interop, TiagoTopicPubNamesASubscriberItCannotWriteToInsteadOfWaitingInSilence) {
  const int domain = test::test_domain(41);
  const auto env = udp_env(domain);
  const auto peer_log = test::temp_log("interop_xcdr2_reader");
  // Its reader of rt/scan accepts XCDR2 only; it waits for a scan that never comes.
  ChildProcess peer({TIAGO_CYCLONE_PEER, "--domain", std::to_string(domain), "--scans", "1", "--xcdr2", "--drive",
                     "0"},
                    env, peer_log);
  const auto pub_log = test::temp_log("interop_pub");
  const auto start = std::chrono::steady_clock::now();
  ChildProcess pub({TIAGO_TOPIC, "pub", "scan", "{range_min: 0.1}", "--once", "--wait", "15"}, env, pub_log);
  EXPECT_EQ(pub.wait(20s), std::optional<int>(1)) << test::read_file(pub_log);
  EXPECT_LT(std::chrono::steady_clock::now() - start, 10s) << "said, not waited out";
  EXPECT_NE(test::read_file(pub_log).find("the 1 subscriber(s) of 'scan' read XCDR2 only"), std::string::npos)
      << test::read_file(pub_log);
  EXPECT_EQ(test::read_file(pub_log).find("publishing #"), std::string::npos) << test::read_file(pub_log);
}

}  // namespace
}  // namespace tiago::dds
