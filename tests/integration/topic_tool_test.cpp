// tiago_topic against real processes: each test starts tiago_dds_peer on a
// domain of its own, runs the tool as a child process with its output in a
// log file, and checks what it printed. The decoder's own tests, on samples
// the generated code serialized, are unit tests beside it
// (common/topic/test/).
#include "common/dds/types.hpp"
#include "common/topic/topic_tool.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <regex>

namespace tiago::dds {
namespace {

using namespace std::chrono_literals;
using test::ChildProcess;
using test::eventually;

constexpr const char* kPeer = TIAGO_DDS_PEER;
constexpr const char* kTool = TIAGO_TOPIC;

NodeOptions shm(int domain) { return NodeOptions{"shm", domain}; }

struct ToolRun {
  std::optional<int> rc;  ///< nullopt: still running at the deadline (then killed)
  std::string output;     ///< stdout and stderr
  std::chrono::duration<double> took{};
};

/// Runs `tiago_topic args...` on `domain` until it exits (at most `limit`).
ToolRun run_tool(const std::vector<std::string>& args, int domain, const std::string& name,
                 std::chrono::milliseconds limit = 15s) {
  std::vector<std::string> argv{kTool};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto log = test::temp_log(name);
  const auto start = std::chrono::steady_clock::now();
  ToolRun r;
  {
    ChildProcess tool(argv, test::dds_env(domain), log);
    r.rc = tool.wait(limit);
  }
  r.took = std::chrono::steady_clock::now() - start;
  r.output = test::read_file(log);
  return r;
}

/// The whitespace-separated fields of the first line of `text` starting with `first`.
std::vector<std::string> fields_of_line(const std::string& text, const std::string& first) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::vector<std::string> fields{std::istream_iterator<std::string>(words), {}};
    if (!fields.empty() && fields[0] == first) return fields;
  }
  return {};
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

void stop(ChildProcess& peer) {
  peer.signal(SIGTERM);
  EXPECT_EQ(peer.wait(10s), std::optional<int>(0)) << "the peer did not end cleanly";
}

TEST(TopicTool, ListShowsEachTopicWithItsTypeAndEndpointCounts) {
  const int domain = test::test_domain(20);
  ChildProcess peer({kPeer, "heartbeat"}, test::dds_env(domain), test::temp_log("topic_list_peer"));
  Node node("topic_list_reader", shm(domain));
  auto sub = node.subscribe<tiago_msgs::msg::Blob>("test/heartbeat", Qos::sensor(), [](const auto&) {});
  ASSERT_TRUE(sub->wait_for_publishers(1, 10s));

  auto r = run_tool({"list", "--wait", "1.5"}, domain, "topic_list");
  ASSERT_EQ(r.rc, std::optional<int>(0)) << r.output;
  EXPECT_EQ(fields_of_line(r.output, "test/heartbeat"),
            (std::vector<std::string>{"test/heartbeat", "tiago_msgs::msg::dds_::Blob_", "1", "1"}))
      << r.output;
  EXPECT_EQ(r.output.find("rt/test/heartbeat"), std::string::npos) << "names are shown without rt/\n" << r.output;
  EXPECT_LT(r.took, 6s);
  stop(peer);
}

TEST(TopicTool, EchoOncePrintsTheLatchedMapWithItsDataSummarised) {
  const int domain = test::test_domain(21);
  const auto peer_log = test::temp_log("topic_map_peer");
  ChildProcess peer({kPeer, "latched-map"}, test::dds_env(domain), peer_log);
  // The map is published before the tool starts: only durability delivers it.
  ASSERT_TRUE(eventually([&] { return test::read_file(peer_log).find("PUBLISHED") != std::string::npos; }, 10s));

  auto r = run_tool({"echo", "map", "--once"}, domain, "topic_echo_map");
  ASSERT_EQ(r.rc, std::optional<int>(0)) << r.output;
  const auto& out = r.output;
  EXPECT_NE(out.find("header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: ''\n"), std::string::npos) << out;
  EXPECT_NE(out.find("info:\n  map_load_time:\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\n  resolution: 0.025\n  width: 180\n  height: 150\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\n  origin:\n    position:\n      x: 0.0\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\ndata: [27000 items] 0, 0, 0, 0, 0, 0, 0, 0, ...\n---\n"), std::string::npos) << out;
  EXPECT_EQ(count_of(out, "---\n"), 1u) << out;
  stop(peer);
}

TEST(TopicTool, EchoCountPrintsThatManyLaserScans) {
  const int domain = test::test_domain(22);
  ChildProcess peer({kPeer, "scan"}, test::dds_env(domain), test::temp_log("topic_scan_peer"));

  // Given with the "rt/" prefix, the topic is accepted too.
  auto r = run_tool({"echo", "rt/scan", "--count", "3", "--max-items", "4"}, domain, "topic_echo_scan");
  ASSERT_EQ(r.rc, std::optional<int>(0)) << r.output;
  const auto& out = r.output;
  EXPECT_EQ(count_of(out, "---\n"), 3u) << out;
  EXPECT_EQ(count_of(out, "\n  frame_id: base_laser\n"), 3u) << out;
  EXPECT_NE(out.find("\nangle_min: -1.5\nangle_max: 1.5\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nrange_max: 10.0\n"), std::string::npos) << out;
  EXPECT_NE(out.find("\nranges: [360 items] 2.5, 2.5, 2.5, 2.5, ...\nintensities: []\n---\n"), std::string::npos)
      << out;
  stop(peer);
}

TEST(TopicTool, EchoOfCameraImagesIsQuickAndShowsTheirPixels) {
  const int domain = test::test_domain(26);
  // 640x480 rgb8 at 30 Hz; the peer waits for the tool's reader to publish.
  ChildProcess peer({kPeer, "images", "--count", "30"}, test::dds_env(domain), test::temp_log("topic_image_peer"));

  // Decoded into DynamicData, one such image took 53 s and 400 MB.
  auto r = run_tool({"echo", "test/image", "--count", "3"}, domain, "topic_echo_image", 10s);
  ASSERT_EQ(r.rc, std::optional<int>(0)) << "3 images not echoed within 10 s\n" << r.output;
  const auto& out = r.output;
  EXPECT_EQ(count_of(out, "---\n"), 3u) << out;
  EXPECT_EQ(count_of(out, "\nheight: 480\nwidth: 640\nencoding: rgb8\nis_bigendian: 0\nstep: 1920\n"), 3u) << out;
  // Each image's first bytes are the peer's pattern for its sequence number
  // (the frame_id): (i * 7 + seq * 13) & 0xff.
  const std::regex image(R"(frame_id: '(\d+)'\n[^]*?\ndata: \[921600 items\] ([0-9, ]+), \.\.\.\n---\n)");
  int images = 0;
  for (std::sregex_iterator it(out.begin(), out.end(), image), end; it != end; ++it, ++images) {
    const int seq = std::stoi((*it)[1]);
    std::string expected;
    for (int i = 0; i < 8; ++i) expected += (i ? ", " : "") + std::to_string((i * 7 + seq * 13) & 0xff);
    EXPECT_EQ((*it)[2].str(), expected) << "image " << seq;
  }
  EXPECT_EQ(images, 3) << out;
  EXPECT_TRUE(peer.wait(15s)) << "the peer did not finish publishing";
}

TEST(TopicTool, HzReportsTheRateOfTheTopic) {
  const int domain = test::test_domain(23);
  ChildProcess peer({kPeer, "scan"}, test::dds_env(domain), test::temp_log("topic_hz_peer"));

  auto r = run_tool({"hz", "scan", "--count", "2"}, domain, "topic_hz");
  ASSERT_EQ(r.rc, std::optional<int>(0)) << r.output;
  std::vector<double> rates;
  const std::regex rate_line(R"(average rate: ([0-9.]+) msg/s\n\tmin: [0-9.]+s max: [0-9.]+s std dev: [0-9.]+s)");
  for (std::sregex_iterator it(r.output.begin(), r.output.end(), rate_line), end; it != end; ++it)
    rates.push_back(std::stod((*it)[1]));
  ASSERT_EQ(rates.size(), 2u) << r.output;
  for (double rate : rates) EXPECT_NEAR(rate, 10.0, 3.0) << "the peer publishes at 10 Hz\n" << r.output;
  EXPECT_LT(r.took, 8s);
  stop(peer);
}

TEST(TopicTool, ATopicNobodyPublishesFailsClearly) {
  const int domain = test::test_domain(24);
  for (const std::string command : {"echo", "hz"}) {
    auto r = run_tool({command, "nobody/here", "--wait", "1"}, domain, "topic_nobody_" + command);
    EXPECT_EQ(r.rc, std::optional<int>(1)) << command << ": " << r.output;
    EXPECT_NE(r.output.find("no publisher of 'nobody/here' within 1 s"), std::string::npos) << command << ": "
                                                                                             << r.output;
    EXPECT_LT(r.took, 5s) << command;
  }
}

TEST(TopicTool, EchoOfATypeThatIsNotTheProjectsNamesTheType) {
  const int domain = test::test_domain(25);
  Node node("foreign_writer", shm(domain));
  // Blob's serialization under a name no IDL of the project declares.
  fdds::TypeSupport type(new tiago_msgs::msg::BlobPubSubType());
  type->setName("acme_msgs::msg::dds_::Gadget_");
  auto* topic = node.shared()->topic("rt/gadget", type);
  auto* writer = node.shared()->publisher()->create_datawriter(topic, fdds::DATAWRITER_QOS_DEFAULT);
  ASSERT_NE(writer, nullptr);

  auto r = run_tool({"echo", "gadget", "--once"}, domain, "topic_foreign");
  EXPECT_EQ(r.rc, std::optional<int>(1)) << r.output;
  EXPECT_NE(r.output.find("'gadget' has type acme_msgs::msg::dds_::Gadget_, which is not one of the project's types"),
            std::string::npos)
      << r.output;
  node.shared()->publisher()->delete_datawriter(writer);
}

TEST(TopicTool, PubWritesTheMessageToTheTopicsReaderWithTheTypeTheReaderHas) {
  // As a user drives the base by hand: the type comes from the reader.
  const int domain = test::test_domain(28);
  Node node("pub_reader", shm(domain));
  std::mutex mutex;
  std::vector<tiago_msgs::msg::WheelSpeeds> got;
  auto sub = node.subscribe<tiago_msgs::msg::WheelSpeeds>("cmd/wheels", Qos::reliable(), [&](const auto& m) {
    std::lock_guard lock(mutex);
    got.push_back(m);
  });
  auto r = run_tool({"pub", "cmd/wheels", "{left: 1.5, right: -2, header: {frame_id: base_link}}", "--count", "3",
                     "--rate", "20"},
                    domain, "topic_pub");
  ASSERT_EQ(r.rc, std::optional<int>(0)) << r.output;
  EXPECT_NE(r.output.find("publishing #3 on cmd/wheels"), std::string::npos) << r.output;
  // Acknowledged before the tool exits; handed to the callback a moment later.
  EXPECT_TRUE(test::eventually(
      [&] {
        std::lock_guard lock(mutex);
        return got.size() >= 3;
      },
      5s));
  std::lock_guard lock(mutex);
  ASSERT_EQ(got.size(), 3u) << r.output;
  for (const auto& m : got) {
    EXPECT_EQ(m.left(), 1.5);
    EXPECT_EQ(m.right(), -2.0);
    EXPECT_EQ(m.header().frame_id(), "base_link");
  }
}

TEST(TopicTool, PubOfAMessageThatDoesNotFitOrToNobodyFailsClearly) {
  const int domain = test::test_domain(29);
  auto r = run_tool({"pub", "cmd/wheels", "{left: 1}", "--once", "--wait", "1"}, domain, "topic_pub_nobody");
  EXPECT_EQ(r.rc, std::optional<int>(1)) << r.output;
  EXPECT_NE(r.output.find("nobody reads or writes 'cmd/wheels' within 1 s: give its type with --type"),
            std::string::npos)
      << r.output;
  r = run_tool({"pub", "cmd/wheels", "{left: 1}", "--type", "tiago_msgs/msg/WheelSpeeds", "--once", "--wait", "1"},
               domain, "topic_pub_unmatched");
  EXPECT_EQ(r.rc, std::optional<int>(1)) << r.output;
  EXPECT_NE(r.output.find("no subscriber of 'cmd/wheels' matched within 1 s: nothing was published"),
            std::string::npos)
      << r.output;
  r = run_tool({"pub", "cmd/wheels", "{lfet: 1}", "--type", "tiago_msgs/msg/WheelSpeeds", "--once"}, domain,
               "topic_pub_misspelt");
  EXPECT_EQ(r.rc, std::optional<int>(1)) << r.output;
  EXPECT_NE(r.output.find("lfet: no such member (the members: header, left, right)"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace tiago::dds
