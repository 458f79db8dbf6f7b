// The DDS layer across process boundaries, over shared memory only: each
// test starts tiago_dds_peer as a separate process on a domain of its own.
#include "common/dds/action.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace tiago::dds {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;
using test::eventually;

constexpr const char* kPeer = TIAGO_DDS_PEER;

NodeOptions shm(int domain) { return NodeOptions{"shm", domain}; }

TEST(DdsProcesses, LargeImagesArriveWholeOverSharedMemoryWithoutUdp) {
  const int domain = test::test_domain(10);
  Node node("image_reader", shm(domain));
  std::mutex m;
  std::vector<int> seqs;
  int bad = 0;
  auto sub = node.subscribe<sensor_msgs::msg::Image>("test/image", Qos::reliable(20), [&](const auto& img) {
    int seq = std::stoi(img.header().frame_id());
    bool ok = img.data().size() == 640u * 480 * 3 && img.width() == 640 && img.encoding() == "rgb8";
    for (std::size_t i = 0; ok && i < img.data().size(); i += 997)
      ok = img.data()[i] == static_cast<std::uint8_t>((i * 7 + seq * 13) & 0xff);
    std::lock_guard lock(m);
    seqs.push_back(seq);
    bad += ok ? 0 : 1;
  });
  ChildProcess peer({kPeer, "images", "--count", "20"}, test::dds_env(domain), test::temp_log("images"));
  ASSERT_TRUE(sub->wait_for_publishers(1, 10s));
  // While both run: neither process has a UDP socket.
  EXPECT_EQ(test::udp_socket_count(peer.pid()), 0);
  EXPECT_EQ(test::udp_socket_count(::getpid()), 0);
  auto rc = peer.wait(30s);
  ASSERT_TRUE(rc) << "peer did not finish";
  EXPECT_EQ(*rc, 0);
  ASSERT_TRUE(eventually([&] { std::lock_guard l(m); return seqs.size() >= 20; }, 5s));
  std::lock_guard lock(m);
  EXPECT_EQ(bad, 0);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(seqs[i], i) << "images arrive once each, in order";
}

TEST(DdsProcesses, LateJoinerReceivesTheLatchedMap) {
  const int domain = test::test_domain(11);
  const auto log = test::temp_log("map");
  ChildProcess peer({kPeer, "latched-map"}, test::dds_env(domain), log);
  // Join only after the map was published (and give discovery no head start).
  ASSERT_TRUE(eventually([&] {
    std::ifstream f(log);
    std::string s((std::istreambuf_iterator<char>(f)), {});
    return s.find("PUBLISHED") != std::string::npos;
  }, 10s));
  std::this_thread::sleep_for(300ms);
  Node node("late_joiner", shm(domain));
  auto map = node.latest<nav_msgs::msg::OccupancyGrid>("map", Qos::latched());
  ASSERT_TRUE(map->wait_for(1, 10s)) << "the latched map never arrived";
  auto m = *map->get();
  EXPECT_EQ(m.info().width(), 180u);
  EXPECT_EQ(m.data().size(), 180u * 150);
  EXPECT_EQ(m.data()[42], 100);
  peer.signal(SIGTERM);
  EXPECT_EQ(peer.wait(10s), std::optional<int>(0));
}

TEST(DdsProcesses, RequestReplyRoundTrip) {
  const int domain = test::test_domain(12);
  ChildProcess peer({kPeer, "plan-server"}, test::dds_env(domain), test::temp_log("plan"));
  Node node("planner_client", shm(domain));
  SteadyClock clock;
  PlanClient client(node, "plan", clock);
  tiago_msgs::msg::PlanGoal goal;
  goal.start().x(0.5);
  goal.goal().x(2.0);
  auto r = client.call(goal, 10s);
  EXPECT_EQ(r.error_code(), ErrorCode::OK) << r.message();
  EXPECT_EQ(r.message(), "from pid " + std::to_string(peer.pid()));
  ASSERT_EQ(r.path().poses().size(), 2u);
  EXPECT_DOUBLE_EQ(r.length(), 1.5);
  // A second request on the same client is independent of the first.
  goal.goal().x(4.0);
  EXPECT_DOUBLE_EQ(client.call(goal, 10s).length(), 3.5);
  peer.signal(SIGTERM);
  EXPECT_EQ(peer.wait(10s), std::optional<int>(0));
}

/// A plan request round trip between two processes on the transport
/// profile `profile` (a name or an .xml path).
void plan_round_trip(int domain, const std::string& profile) {
  auto env = test::dds_env(domain);
  env["TIAGO_DDS_PROFILE"] = profile;
  ChildProcess peer({kPeer, "plan-server"}, env, test::temp_log("plan_" + std::to_string(domain)));
  Node node("planner_client", NodeOptions{profile, domain});
  SteadyClock clock;
  PlanClient client(node, "plan", clock);
  tiago_msgs::msg::PlanGoal goal;
  goal.goal().x(2.5);
  auto r = client.call(goal, 10s);
  EXPECT_EQ(r.error_code(), ErrorCode::OK) << r.message();
  EXPECT_DOUBLE_EQ(r.length(), 2.5);
  peer.signal(SIGTERM);
  EXPECT_EQ(peer.wait(10s), std::optional<int>(0));
}

TEST(DdsProcesses, RequestReplyOverTheUdpProfile) { plan_round_trip(test::test_domain(16), "udp"); }

TEST(DdsProcesses, RequestReplyThroughADiscoveryServer) {
  const int domain = test::test_domain(17);
  // The shipped profile with a port of this test's own, so that parallel
  // runs do not share a server.
  const int port = 11811 + domain;
  auto xml = test::read_file(std::string(TIAGO_SOURCE_DIR) + "/deploy/dds/discovery_client.xml");
  ASSERT_FALSE(xml.empty());
  const std::string stem = "discovery_test_" + std::to_string(::getpid());
  auto replace = [&](const std::string& from, const std::string& to) {
    auto at = xml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    xml.replace(at, from.size(), to);
  };
  replace("<port>11811</port>", "<port>" + std::to_string(port) + "</port>");
  replace("profile_name=\"tiago_discovery_client\"", "profile_name=\"tiago_" + stem + "\"");
  const auto path = (std::filesystem::temp_directory_path() / (stem + ".xml")).string();
  {
    std::ofstream f(path);
    f << xml;
  }
  // The server itself: `fastdds discovery` is a Python wrapper that starts
  // it as a child and leaves it running when the wrapper gets SIGTERM.
  ChildProcess server({"/usr/bin/fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", std::to_string(port)},
                      {}, test::temp_log("discovery_server"));
  std::this_thread::sleep_for(300ms);
  ASSERT_TRUE(server.running()) << test::read_file(test::temp_log("discovery_server"));
  plan_round_trip(domain, path);
  server.signal(SIGTERM);
  EXPECT_TRUE(server.wait(5s).has_value()) << "the discovery server did not stop on SIGTERM";
  std::filesystem::remove(path);
}

TEST(DdsProcesses, RequestToAServiceThatIsNotRunningTimesOutClearly) {
  const int domain = test::test_domain(13);
  Node node("lonely_client", shm(domain));
  SteadyClock clock;
  NavigateClient client(node, "navigate", clock);
  const auto start = std::chrono::steady_clock::now();
  auto r = client.call(tiago_msgs::msg::NavigateGoal{}, 1500ms);
  const auto waited = std::chrono::steady_clock::now() - start;
  EXPECT_EQ(r.error_code(), ErrorCode::TIMEOUT);
  EXPECT_NE(r.message().find("no server for 'navigate'"), std::string::npos) << r.message();
  EXPECT_GE(waited, 1500ms);
  EXPECT_LT(waited, 5s);
}

TEST(DdsProcesses, AServerKilledWhileServingEndsItsGoalAtOnceAndTheRetryReachesItsSuccessor) {
  const int domain = test::test_domain(18);
  std::set<std::string> theirs;
  {
    Node node("planner_client", shm(domain));
    SteadyClock clock;
    PlanClient client(node, "plan", clock);
    const auto before = test::shm_files();
    ChildProcess silent({kPeer, "plan-server", "--silent"}, test::dds_env(domain), test::temp_log("silent_plan"));
    const auto seq = client.send(tiago_msgs::msg::PlanGoal{}, 60s);
    ASSERT_TRUE(eventually([&] { return client.state(seq) == GoalState::kActive; }, 10s));
    theirs = test::shm_files_made_by(silent.pid(), before);
    const auto killed = std::chrono::steady_clock::now();
    silent.signal(SIGKILL);
    ASSERT_TRUE(eventually([&] { return is_final(client.state(seq)); }, 5s)) << "the goal outlived its server";
    const auto noticed = std::chrono::steady_clock::now() - killed;
    EXPECT_LT(noticed, 2500ms) << "ended after " << std::chrono::duration<double>(noticed).count() << " s";
    const auto lost = *client.result(seq);
    EXPECT_EQ(lost.error_code(), ErrorCode::SERVER_LOST) << lost.message();
    EXPECT_NE(lost.message().find("the server of 'plan' went away"), std::string::npos) << lost.message();
    silent.wait(5s);

    ChildProcess successor({kPeer, "plan-server"}, test::dds_env(domain), test::temp_log("successor_plan"));
    tiago_msgs::msg::PlanGoal retry;
    retry.goal().x(1.25);
    const auto r = client.call(retry, 10s);
    EXPECT_EQ(r.error_code(), ErrorCode::OK) << r.message();
    EXPECT_EQ(r.message(), "from pid " + std::to_string(successor.pid()));
    // On ports of its own: the killed one's, taken over, are re-created
    // under the feet of the participants still writing into them, and
    // nothing would reach the successor (common/dds/node.cpp).
    for (const auto& f : test::shm_files_mapped(successor.pid()))
      EXPECT_EQ(theirs.count(f), 0u) << f << " of the killed server is the successor's too";
    successor.signal(SIGTERM);
    EXPECT_EQ(successor.wait(10s), std::optional<int>(0));
  }
  test::remove_shm_left_by_killed(domain, theirs);
}

TEST(DdsProcesses, KilledPublisherIsNoticedThroughItsParticipantsLease) {
  const int domain = test::test_domain(14);
  std::set<std::string> theirs;
  {
    Node node("watcher", shm(domain));
    auto sub = node.subscribe<tiago_msgs::msg::Blob>("test/heartbeat", Qos::sensor(), [](const auto&) {});
    const auto before = test::shm_files();
    ChildProcess peer({kPeer, "heartbeat"}, test::dds_env(domain), test::temp_log("heartbeat"));
    ASSERT_TRUE(eventually([&] { return sub->matched() == 1 && sub->received() > 3; }, 10s));
    theirs = test::shm_files_made_by(peer.pid(), before);
    const auto killed = std::chrono::steady_clock::now();
    peer.signal(SIGKILL);
    ASSERT_TRUE(eventually([&] { return sub->matched() == 0; }, 5s)) << "a dead publisher stayed matched";
    const auto noticed = std::chrono::steady_clock::now() - killed;
    EXPECT_LT(noticed, 2500ms) << "noticed after " << std::chrono::duration<double>(noticed).count() << " s";
    peer.wait(5s);
  }
  // kill -9 leaves the peer's shared memory behind (facts/fastdds.md).
  test::remove_shm_left_by_killed(domain, theirs);
}

TEST(DdsProcesses, SigtermLeavesNoSharedMemoryBehind) {
  const int domain = test::test_domain(15);
  std::set<std::string> theirs;
  {
    Node node("observer", shm(domain));
    auto sub = node.subscribe<tiago_msgs::msg::Blob>("test/heartbeat", Qos::sensor(), [](const auto&) {});
    const auto before = test::shm_files();
    ChildProcess peer({kPeer, "heartbeat"}, test::dds_env(domain), test::temp_log("sigterm"));
    ASSERT_TRUE(eventually([&] { return sub->received() > 3; }, 10s));
    // What the peer made: its data segment and its port.
    theirs = test::shm_files_made_by(peer.pid(), before);
    ASSERT_GE(theirs.size(), 2u) << "the peer made no shared memory of its own";
    peer.signal(SIGTERM);
    ASSERT_EQ(peer.wait(10s), std::optional<int>(0)) << "SIGTERM must end the peer cleanly";
  }
  // Fast DDS removes a port file when its last user lets go: here, once
  // this process's participant is deleted too.
  for (const auto& f : theirs) EXPECT_FALSE(std::filesystem::exists(f)) << f << " was left behind";
}

}  // namespace
}  // namespace tiago::dds
