// tiago_topic against real processes: each test starts tiago_dds_peer on a
// domain of its own, runs the tool as a child process with its output in a
// log file, and checks what it printed. The printer is also checked on its
// own, on samples serialized by the generated code.
#include "common/dds/types.hpp"
#include "common/topic/topic_tool.hpp"
#include "tests/support/process.hpp"

#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#ifndef TIAGO_DDS_PEER
#error "TIAGO_DDS_PEER must name the peer executable"
#endif
#ifndef TIAGO_TOPIC
#error "TIAGO_TOPIC must name the tiago_topic executable"
#endif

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

// ---- the printer and the helpers, in this process ------------------------------

/// `msg` serialized by its generated type, decoded as a DynamicData and formatted.
template <class T> std::string formatted(const T& msg, const std::string& dds_type, std::size_t max_items) {
  namespace ftypes = eprosima::fastrtps::types;
  typename TypeSupport<T>::type generated;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(generated.getSerializedSizeProvider(const_cast<T*>(&msg))());
  EXPECT_TRUE(generated.serialize(const_cast<T*>(&msg), &payload));
  auto type = topic::project_type(dds_type);
  EXPECT_TRUE(type) << dds_type;
  if (!type) return {};
  ftypes::DynamicPubSubType dynamic(type);
  auto* data = ftypes::DynamicDataFactory::get_instance()->create_data(type);
  EXPECT_TRUE(dynamic.deserialize(&payload, data));
  auto text = topic::format_sample(*data, type, max_items);
  ftypes::DynamicDataFactory::get_instance()->delete_data(data);
  return text;
}

TEST(TopicToolFormat, NamesMapBetweenTheWireAndTheTypeObjects) {
  EXPECT_EQ(topic::type_object_name("sensor_msgs::msg::dds_::LaserScan_"), "sensor_msgs::msg::LaserScan");
  EXPECT_EQ(topic::type_object_name("tiago_msgs::msg::dds_::PlanGoal_"), "tiago_msgs::msg::PlanGoal");
  EXPECT_EQ(topic::type_object_name("NotRos"), "NotRos");
  EXPECT_EQ(topic::user_topic("rt/scan"), "scan");
  EXPECT_EQ(topic::user_topic("rq/planRequest"), "rq/planRequest");
  EXPECT_TRUE(topic::project_type("nav_msgs::msg::dds_::OccupancyGrid_"));
  EXPECT_TRUE(topic::project_type("tiago_msgs::msg::dds_::TreeStatus_"));
  EXPECT_FALSE(topic::project_type("acme_msgs::msg::dds_::Gadget_"));
}

TEST(TopicToolFormat, ArraysStringsAndNestedStructs) {
  sensor_msgs::msg::CameraInfo info;
  info.header().frame_id("0");  // reads as a number: quoted
  info.distortion_model("plumb_bob");
  info.d() = {0.1, -0.25};
  for (int i = 0; i < 9; ++i) info.k()[i] = i + 1;
  info.roi().width(64);
  info.roi().do_rectify(true);
  const auto text = formatted(info, "sensor_msgs::msg::dds_::CameraInfo_", 8);
  EXPECT_NE(text.find("header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: '0'\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\ndistortion_model: plumb_bob\nd: [0.1, -0.25]\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nk: [9 items] 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, ...\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\np: [12 items] 0.0, "), std::string::npos) << text;
  EXPECT_NE(text.find("\nroi:\n  x_offset: 0\n  y_offset: 0\n  height: 0\n  width: 64\n  do_rectify: true\n"),
            std::string::npos)
      << text;
}

TEST(TopicToolFormat, SequencesOfStructsAndOfStrings) {
  nav_msgs::msg::Path path;
  path.header().frame_id("map");
  for (int i = 0; i < 3; ++i) {
    geometry_msgs::msg::PoseStamped p;
    p.pose().position().x(i + 0.5);
    path.poses().push_back(p);
  }
  const auto text = formatted(path, "nav_msgs::msg::dds_::Path_", 2);
  EXPECT_NE(text.find("\nposes:  # 3 items, the first 2 shown\n  - header:\n      stamp:\n        sec: 0\n"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\n    pose:\n      position:\n        x: 0.5\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n        x: 1.5\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("x: 2.5"), std::string::npos) << "only the first 2 are shown\n" << text;

  sensor_msgs::msg::JointState joints;
  joints.name() = {"torso_lift", "arm: 1"};
  joints.position() = {0.25, 1.0};
  const auto j = formatted(joints, "sensor_msgs::msg::dds_::JointState_", 8);
  EXPECT_NE(j.find("\nname: [torso_lift, 'arm: 1']\nposition: [0.25, 1.0]\nvelocity: []\n"), std::string::npos) << j;
}

TEST(TopicToolFormat, RateStatsOfAWindow) {
  auto s = topic::rate_stats({0.1, 0.2, 0.3, 0.4}, 0.0);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->rate, 10.0, 1e-9);
  EXPECT_NEAR(s->min_s, 0.1, 1e-9);
  EXPECT_NEAR(s->max_s, 0.1, 1e-9);
  EXPECT_NEAR(s->std_dev_s, 0.0, 1e-9);
  EXPECT_EQ(s->messages, 4u);
  s = topic::rate_stats({1.0, 1.5}, std::nullopt);  // one interval of 0.5 s
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->rate, 2.0, 1e-9);
  EXPECT_FALSE(topic::rate_stats({1.0}, std::nullopt));
  EXPECT_FALSE(topic::rate_stats({}, 1.0));
}

}  // namespace
}  // namespace tiago::dds
