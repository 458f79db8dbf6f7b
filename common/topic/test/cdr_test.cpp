// SampleFormatter and the type objects, in this process: samples of every
// project type serialized by the generated code read back as Fast DDS's own
// DynamicData reads them, to their last byte, in either byte order; broken
// samples fail clearly.
#include "common/dds/types.hpp"
#include "common/topic/cdr.hpp"

#include <fastcdr/Cdr.h>
#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicTypeBuilderFactory.h>
#include <fastrtps/types/DynamicTypeBuilderPtr.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <regex>
#include <sstream>

namespace tiago::dds {
namespace {

/// `msg` serialized by its generated type: encapsulation header and CDR.
template <class T> std::vector<std::uint8_t> serialized(const T& msg) {
  typename TypeSupport<T>::type generated;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(generated.getSerializedSizeProvider(const_cast<T*>(&msg))());
  EXPECT_TRUE(generated.serialize(const_cast<T*>(&msg), &payload));
  return {payload.data, payload.data + payload.length};
}

/// The DDS type name of T ("sensor_msgs::msg::dds_::Image_").
template <class T> std::string dds_name() {
  typename TypeSupport<T>::type generated;
  return generated.getName();
}

/// `msg` serialized by its generated type, decoded and formatted by tiago_topic.
template <class T> std::string formatted(const T& msg, const std::string& dds_type, std::size_t max_items) {
  auto type = topic::project_type(dds_type);
  EXPECT_TRUE(type) << dds_type;
  if (!type) return {};
  return topic::format_sample(serialized(msg), type, max_items);
}

/// `msg` formatted as the samples of its topic are.
template <class T> std::string formatted(const T& msg, std::size_t max_items) {
  return formatted(msg, dds_name<T>(), max_items);
}

// Samples of the project's types: string lengths and sequence sizes vary with v,
// moving what follows them off and on alignment.

/// A string of `n` characters: lengths that move what follows off alignment.
std::string text_of(std::size_t n, char c = 'a') { return std::string(n, c); }

std_msgs::msg::Header header_of(int v) {
  std_msgs::msg::Header h;
  h.stamp().sec(-3 + v);
  h.stamp().nanosec(static_cast<std::uint32_t>(v) * 250'000'000u);
  h.frame_id(text_of(static_cast<std::size_t>(v % 5), 'f'));
  return h;
}

geometry_msgs::msg::Pose pose_of(int v) {
  geometry_msgs::msg::Pose p;
  p.position().x(v + 0.5);
  p.position().y(-v * 0.125);
  p.position().z(1e-9 * v);
  p.orientation().z(0.25);
  p.orientation().w(std::sqrt(1 - 0.0625));
  return p;
}

tiago_msgs::msg::GoalId goal_id_of(int v) {
  tiago_msgs::msg::GoalId g;
  g.client(text_of(static_cast<std::size_t>(v % 4) + 1, 'c'));  // then a uint64: alignment 8
  g.seq(0x1'0000'0000ull * static_cast<std::uint64_t>(v) + 7);
  return g;
}

nav_msgs::msg::OccupancyGrid grid_of(int v) {
  nav_msgs::msg::OccupancyGrid m;
  m.header(header_of(v));
  m.info().width(static_cast<std::uint32_t>(10 + v));
  m.info().height(3);
  m.info().resolution(0.05f);
  m.info().origin(pose_of(v));
  m.data().resize(static_cast<std::size_t>(30 + 3 * v));
  for (std::size_t i = 0; i < m.data().size(); ++i) m.data()[i] = static_cast<char>(i % 3 == 0 ? -1 : i % 101);
  return m;
}

sensor_msgs::msg::LaserScan scan_of(int v) {
  sensor_msgs::msg::LaserScan s;
  s.header(header_of(v));
  s.angle_min(-1.5f);
  s.angle_max(1.5f);
  s.angle_increment(3.0f / 360);
  s.range_max(std::numeric_limits<float>::infinity());
  for (int i = 0; i < 3 * v; ++i) s.ranges().push_back(0.1f * static_cast<float>(i));
  if (v % 2) s.intensities() = {std::numeric_limits<float>::quiet_NaN(), 100.0f};
  return s;
}

sensor_msgs::msg::JointState joints_of(int v) {
  sensor_msgs::msg::JointState j;
  j.header(header_of(v));
  for (int i = 0; i < v; ++i) j.name().push_back(i % 2 ? "arm_" + std::to_string(i) + "_joint" : "true");
  for (int i = 0; i < v; ++i) j.position().push_back(i * 0.1);
  if (v % 2) j.velocity() = {-0.5};
  for (int i = 0; i + 1 < v; ++i) j.effort().push_back(1e6 * i);
  return j;
}

sensor_msgs::msg::CameraInfo camera_info_of(int v) {
  sensor_msgs::msg::CameraInfo c;
  c.header(header_of(v));
  c.height(240);
  c.width(320);
  c.distortion_model(v % 2 ? "plumb_bob" : "");
  for (int i = 0; i < v % 6; ++i) c.d().push_back(0.01 * i);
  for (int i = 0; i < 9; ++i) c.k()[i] = i == 8 ? 1.0 : 250.0 + i;
  for (int i = 0; i < 9; ++i) c.r()[i] = i % 4 == 0 ? 1.0 : 0.0;
  for (int i = 0; i < 12; ++i) c.p()[i] = 0.5 * i;
  c.binning_x(static_cast<std::uint32_t>(v));
  c.roi().x_offset(1);
  c.roi().width(64);
  c.roi().do_rectify(v % 2 == 1);
  return c;
}

nav_msgs::msg::Path path_of(int v) {
  nav_msgs::msg::Path p;
  p.header(header_of(v));
  for (int i = 0; i < v; ++i) {
    geometry_msgs::msg::PoseStamped s;
    s.header(header_of(i));
    s.pose(pose_of(i));
    p.poses().push_back(s);
  }
  return p;
}

sensor_msgs::msg::Image image_of(int v, std::uint32_t width = 4, std::uint32_t height = 3) {
  sensor_msgs::msg::Image img;
  img.header(header_of(v));
  img.width(width);
  img.height(height);
  img.encoding(v % 2 ? "rgb8" : "32FC1");
  img.step(width * 3);
  img.data().resize(std::size_t{width} * height * 3);
  for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = static_cast<std::uint8_t>(i * 7 + v);
  return img;
}

tiago_msgs::msg::GroundTruth ground_truth_of(int v) {
  tiago_msgs::msg::GroundTruth g;
  g.header(header_of(v));
  g.robot(pose_of(v));
  for (int i = 0; i < v; ++i) {
    tiago_msgs::msg::ObjectPose o;
    o.name(i % 2 ? "jar: honey" : "cereal_box");
    o.pose(pose_of(i + 1));
    g.objects().push_back(o);
  }
  g.collisions(static_cast<std::uint32_t>(v * 3));
  return g;
}

tiago_msgs::msg::TreeStatus tree_status_of(int v) {
  tiago_msgs::msg::TreeStatus t;
  t.header(header_of(v));
  t.tree(text_of(static_cast<std::size_t>(v), 't'));
  t.status(static_cast<std::uint8_t>(v % 4));
  t.message(v % 2 ? "line one\nline two" : "it's done");
  for (int i = 0; i < v; ++i) {
    tiago_msgs::msg::TreeNodeStatus n;
    n.name(text_of(static_cast<std::size_t>(i + 1), 'n'));
    n.type(i % 2 ? "Sequence" : "-Action");
    n.status(static_cast<std::uint8_t>(i % 4));
    t.nodes().push_back(n);
  }
  return t;
}

tiago_msgs::msg::Detections detections_of(int v) {
  tiago_msgs::msg::Detections d;
  d.header(header_of(v));
  for (int i = 0; i < v; ++i) {
    tiago_msgs::msg::Detection x;
    x.object_class(i % 2 ? "jar" : "cereal_box");
    x.label(text_of(static_cast<std::size_t>(i), 'l'));
    x.position().x(i * 0.3);
    x.position_sigma(0.01);
    x.box().width(static_cast<std::uint32_t>(10 * i));
    x.box().do_rectify(i % 2 == 0);
    x.sightings(static_cast<std::uint32_t>(i + 1));
    x.track_id(static_cast<std::uint32_t>(100 + i));
    d.detections().push_back(x);
  }
  return d;
}

tiago_msgs::msg::PlanResult plan_result_of(int v) {
  tiago_msgs::msg::PlanResult r;
  r.goal_id(goal_id_of(v));
  r.error_code(static_cast<std::uint16_t>(v % 14));
  r.message(text_of(static_cast<std::size_t>(v % 3), 'm'));
  r.path(path_of(v % 3));
  r.length(v * 1.5);
  r.planning_time(0.001 * v);
  return r;
}

tiago_msgs::msg::NavigateGoal navigate_goal_of(int v) {
  tiago_msgs::msg::NavigateGoal g;
  g.goal_id(goal_id_of(v));
  g.mode(static_cast<std::uint8_t>(v % 4));
  g.path(path_of(v % 2));
  g.goal().x(1.0);
  g.goal().theta(-3.14159);
  g.use_final_heading(v % 2 == 0);
  g.position_tolerance(0.05);
  g.max_speed(v * 0.1);
  return g;
}

tiago_msgs::msg::ManipulateGoal manipulate_goal_of(int v) {
  tiago_msgs::msg::ManipulateGoal g;
  g.goal_id(goal_id_of(v));
  g.action(static_cast<std::uint8_t>(v % 5));
  g.pose_name(text_of(static_cast<std::size_t>(v % 4), 'p'));
  g.target().z(0.8);
  g.object_label(v % 2 ? "jam_red" : "null");
  g.max_force(16);
  return g;
}

tiago_msgs::msg::ClockAck clock_ack_of(int v) {
  tiago_msgs::msg::ClockAck a;
  a.participant(text_of(static_cast<std::size_t>(v), 'q'));
  a.stamp().sec(v);
  a.leaving(v % 2 == 1);
  return a;
}

tiago_msgs::msg::Blob blob_of(int v) {
  tiago_msgs::msg::Blob b;
  b.seq(static_cast<std::uint64_t>(v) << 40);
  b.data().assign(static_cast<std::size_t>(v * 5), static_cast<std::uint8_t>(v));
  return b;
}

tiago_msgs::msg::JointCommand joint_command_of(int v) {
  tiago_msgs::msg::JointCommand c;
  c.header(header_of(v));
  for (int i = 0; i < v; ++i) c.name().push_back(text_of(static_cast<std::size_t>(i), 'j'));
  for (int i = 0; i < v; ++i) c.position().push_back(-i * 0.2);
  if (v % 2) c.max_velocity() = {0.5};
  return c;
}

TEST(Cdr, NamesMapBetweenTheWireAndTheTypeObjects) {
  EXPECT_EQ(topic::type_object_name("sensor_msgs::msg::dds_::LaserScan_"), "sensor_msgs::msg::LaserScan");
  EXPECT_EQ(topic::type_object_name("tiago_msgs::msg::dds_::PlanGoal_"), "tiago_msgs::msg::PlanGoal");
  EXPECT_EQ(topic::type_object_name("NotRos"), "NotRos");
  EXPECT_TRUE(topic::project_type("nav_msgs::msg::dds_::OccupancyGrid_"));
  EXPECT_TRUE(topic::project_type("tiago_msgs::msg::dds_::TreeStatus_"));
  EXPECT_FALSE(topic::project_type("acme_msgs::msg::dds_::Gadget_"));
}

TEST(Cdr, ArraysStringsAndNestedStructs) {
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

TEST(Cdr, SequencesOfStructsAndOfStrings) {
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

/// What the decoder printed must be what the DynamicData printer it replaced
/// printed: these texts are that printer's output for the same samples.
struct Golden {
  std::string what;
  std::string text;
  std::string expected;
};

TEST(Cdr, SamplesOfTheProjectsTypesReadAsWithDynamicData) {
  const Golden cases[] = {
      {"OccupancyGrid", formatted(grid_of(3), 8), R"(header:
  stamp:
    sec: 0
    nanosec: 750000000
  frame_id: fff
info:
  map_load_time:
    sec: 0
    nanosec: 0
  resolution: 0.05
  width: 13
  height: 3
  origin:
    position:
      x: 3.5
      y: -0.375
      z: 3.0000000000000004e-09
    orientation:
      x: 0.0
      y: 0.0
      z: 0.25
      w: 0.9682458365518543
data: [39 items] -1, 1, 2, -1, 4, 5, -1, 7, ...
)"},
      {"LaserScan", formatted(scan_of(5), 8), R"(header:
  stamp:
    sec: 2
    nanosec: 1250000000
  frame_id: ''
angle_min: -1.5
angle_max: 1.5
angle_increment: 0.008333334
time_increment: 0.0
scan_time: 0.0
range_min: 0.0
range_max: inf
ranges: [15 items] 0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, ...
intensities: [nan, 100.0]
)"},
      {"JointState", formatted(joints_of(3), 2), R"(header:
  stamp:
    sec: 0
    nanosec: 750000000
  frame_id: fff
name: [3 items] 'true', arm_1_joint, ...
position: [3 items] 0.0, 0.1, ...
velocity: [-0.5]
effort: [0.0, 1000000.0]
)"},
      {"CameraInfo", formatted(camera_info_of(3), 8), R"(header:
  stamp:
    sec: 0
    nanosec: 750000000
  frame_id: fff
height: 240
width: 320
distortion_model: plumb_bob
d: [0.0, 0.01, 0.02]
k: [9 items] 250.0, 251.0, 252.0, 253.0, 254.0, 255.0, 256.0, 257.0, ...
r: [9 items] 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, ...
p: [12 items] 0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, ...
binning_x: 3
binning_y: 0
roi:
  x_offset: 1
  y_offset: 0
  height: 0
  width: 64
  do_rectify: true
)"},
      {"Path", formatted(path_of(3), 1), R"(header:
  stamp:
    sec: 0
    nanosec: 750000000
  frame_id: fff
poses:  # 3 items, the first 1 shown
  - header:
      stamp:
        sec: -3
        nanosec: 0
      frame_id: ''
    pose:
      position:
        x: 0.5
        y: 0.0
        z: 0.0
      orientation:
        x: 0.0
        y: 0.0
        z: 0.25
        w: 0.9682458365518543
)"},
      {"Image", formatted(image_of(1), 8), R"(header:
  stamp:
    sec: -2
    nanosec: 250000000
  frame_id: f
height: 3
width: 4
encoding: rgb8
is_bigendian: 0
step: 12
data: [36 items] 1, 8, 15, 22, 29, 36, 43, 50, ...
)"},
      {"GroundTruth", formatted(ground_truth_of(3), 1), R"(header:
  stamp:
    sec: 0
    nanosec: 750000000
  frame_id: fff
robot:
  position:
    x: 3.5
    y: -0.375
    z: 3.0000000000000004e-09
  orientation:
    x: 0.0
    y: 0.0
    z: 0.25
    w: 0.9682458365518543
objects:  # 3 items, the first 1 shown
  - name: cereal_box
    pose:
      position:
        x: 1.5
        y: -0.125
        z: 1e-09
      orientation:
        x: 0.0
        y: 0.0
        z: 0.25
        w: 0.9682458365518543
collisions: 9
held: ''
)"},
      {"TreeStatus", formatted(tree_status_of(3), 2), R"(header:
  stamp:
    sec: 0
    nanosec: 750000000
  frame_id: fff
tree: ttt
status: 3
message: "line one\nline two"
nodes:  # 3 items, the first 2 shown
  - name: n
    type: '-Action'
    status: 0
  - name: nn
    type: Sequence
    status: 1
)"},
      {"PlanResult", formatted(plan_result_of(5), 8), R"(goal_id:
  client: cc
  seq: 21474836487
  stamp:
    sec: 0
    nanosec: 0
error_code: 5
message: mm
path:
  header:
    stamp:
      sec: -1
      nanosec: 500000000
    frame_id: ff
  poses:
    - header:
        stamp:
          sec: -3
          nanosec: 0
        frame_id: ''
      pose:
        position:
          x: 0.5
          y: 0.0
          z: 0.0
        orientation:
          x: 0.0
          y: 0.0
          z: 0.25
          w: 0.9682458365518543
    - header:
        stamp:
          sec: -2
          nanosec: 250000000
        frame_id: f
      pose:
        position:
          x: 1.5
          y: -0.125
          z: 1e-09
        orientation:
          x: 0.0
          y: 0.0
          z: 0.25
          w: 0.9682458365518543
length: 7.5
planning_time: 0.005
)"},
      {"ManipulateGoal", formatted(manipulate_goal_of(2), 8), R"(goal_id:
  client: ccc
  seq: 8589934599
  stamp:
    sec: 0
    nanosec: 0
action: 2
pose_name: pp
target:
  x: 0.0
  y: 0.0
  z: 0.8
object_label: 'null'
max_force: 16.0
)"},
      {"Blob", formatted(blob_of(3), 8), R"(seq: 3298534883328
data: [15 items] 3, 3, 3, 3, 3, 3, 3, 3, ...
)"},
  };
  for (const auto& c : cases) EXPECT_EQ(c.text, c.expected) << c.what;
}

/// Checks that decoding `msg` ends exactly at its last byte: its bytes
/// decode, and without the last one they do not.
template <class T> void decodes_to_the_last_byte(const T& msg) {
  const auto name = dds_name<T>();
  const auto type = topic::project_type(name);
  ASSERT_TRUE(type) << name;
  auto bytes = serialized(msg);
  for (std::size_t max_items : {0u, 1u, 8u}) {
    EXPECT_NO_THROW(topic::format_sample(bytes, type, max_items)) << name;
    auto cut = bytes;
    cut.pop_back();
    EXPECT_THROW(topic::format_sample(cut, type, max_items), topic::TopicError) << name << " " << max_items;
  }
}

TEST(Cdr, EveryProjectTypeDecodesToItsLastByte) {
  for (int v = 0; v < 6; ++v) {
    decodes_to_the_last_byte(grid_of(v));
    decodes_to_the_last_byte(scan_of(v));
    decodes_to_the_last_byte(joints_of(v));
    decodes_to_the_last_byte(camera_info_of(v));
    decodes_to_the_last_byte(path_of(v));
    decodes_to_the_last_byte(image_of(v));
    decodes_to_the_last_byte(ground_truth_of(v));
    decodes_to_the_last_byte(tree_status_of(v));
    decodes_to_the_last_byte(detections_of(v));
    decodes_to_the_last_byte(plan_result_of(v));
    decodes_to_the_last_byte(navigate_goal_of(v));
    decodes_to_the_last_byte(manipulate_goal_of(v));
    decodes_to_the_last_byte(clock_ack_of(v));
    decodes_to_the_last_byte(blob_of(v));
    decodes_to_the_last_byte(joint_command_of(v));
    decodes_to_the_last_byte(header_of(v));
  }
  decodes_to_the_last_byte(builtin_interfaces::msg::Time());
  decodes_to_the_last_byte(geometry_msgs::msg::PointStamped());
  decodes_to_the_last_byte(geometry_msgs::msg::PoseStamped());
  decodes_to_the_last_byte(geometry_msgs::msg::Pose2D());
  decodes_to_the_last_byte(geometry_msgs::msg::Twist());
  decodes_to_the_last_byte(rosgraph_msgs::msg::Clock());
  decodes_to_the_last_byte(tiago_msgs::msg::WheelSpeeds());
  decodes_to_the_last_byte(tiago_msgs::msg::GripperCommand());
  decodes_to_the_last_byte(tiago_msgs::msg::GripperState());
  decodes_to_the_last_byte(tiago_msgs::msg::Compass());
  decodes_to_the_last_byte(tiago_msgs::msg::GoalCancel());
  decodes_to_the_last_byte(tiago_msgs::msg::GoalStatus());
  decodes_to_the_last_byte(tiago_msgs::msg::PlanGoal());
  decodes_to_the_last_byte(tiago_msgs::msg::PlanFeedback());
  decodes_to_the_last_byte(tiago_msgs::msg::NavigateFeedback());
  decodes_to_the_last_byte(tiago_msgs::msg::NavigateResult());
  decodes_to_the_last_byte(tiago_msgs::msg::ManipulateFeedback());
  decodes_to_the_last_byte(tiago_msgs::msg::ManipulateResult());
}

/// `msg` serialized big-endian, as a writer on a big-endian machine sends it.
template <class T> std::vector<std::uint8_t> serialized_big_endian(const T& msg) {
  std::vector<char> buffer(serialized(msg).size() + 64);
  eprosima::fastcdr::FastBuffer fast(buffer.data(), buffer.size());
  eprosima::fastcdr::Cdr cdr(fast, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  msg.serialize(cdr);
  return {buffer.data(), buffer.data() + cdr.getSerializedDataLength()};
}

TEST(Cdr, BigEndianSamplesReadTheSame) {
  const auto check = [](const auto& msg) {
    using T = std::decay_t<decltype(msg)>;
    const auto type = topic::project_type(dds_name<T>());
    const auto big = serialized_big_endian(msg);
    ASSERT_EQ(big[1], 0x00) << "CDR_BE";
    EXPECT_EQ(topic::format_sample(big, type, 3), formatted(msg, 3)) << dds_name<T>();
  };
  check(camera_info_of(3));
  check(ground_truth_of(2));
  check(scan_of(5));
  check(plan_result_of(5));
  check(joints_of(4));
}

TEST(Cdr, MalformedSamplesFailClearly) {
  const auto type = topic::project_type(dds_name<sensor_msgs::msg::Image>());
  auto bytes = serialized(image_of(1, 640, 480));
  auto half = bytes;
  half.resize(bytes.size() / 2);
  try {
    topic::format_sample(half, type, 8);
    ADD_FAILURE() << "a truncated image was decoded";
  } catch (const topic::TopicError& e) {
    EXPECT_NE(std::string(e.what()).find("the sample ends at byte " + std::to_string(half.size()) +
                                         ", before its type does"),
              std::string::npos)
        << e.what();
  }
  auto xcdr2 = bytes;
  xcdr2[1] = 0x07;  // PLAIN_CDR2_LE
  try {
    topic::format_sample(xcdr2, type, 8);
    ADD_FAILURE() << "XCDR2 was decoded";
  } catch (const topic::TopicError& e) {
    EXPECT_NE(std::string(e.what()).find("encoded as 0x0007, not plain CDR"), std::string::npos) << e.what();
  }
  EXPECT_THROW(topic::format_sample({0x00, 0x01}, type, 8), topic::TopicError);
  namespace ftypes = eprosima::fastrtps::types;
  EXPECT_THROW(topic::SampleFormatter(ftypes::DynamicType_ptr()), topic::TopicError);
  EXPECT_THROW(topic::SampleFormatter(ftypes::DynamicTypeBuilderFactory::get_instance()->create_int32_type()),
               topic::TopicError);
}

TEST(Cdr, ALargeImageIsSummarisedFromItsFirstBytes) {
  const auto type = topic::project_type(dds_name<sensor_msgs::msg::Image>());
  const topic::SampleFormatter formatter(type);
  const auto bytes = serialized(image_of(0, 640, 480));
  ASSERT_GT(bytes.size(), 640u * 480 * 3);
  const auto text = formatter.format(bytes.data(), bytes.size(), 8);
  EXPECT_NE(text.find("\nwidth: 640\nencoding: 32FC1\nis_bigendian: 0\nstep: 1920\n"
                      "data: [921600 items] 0, 7, 14, 21, 28, 35, 42, 49, ...\n"),
            std::string::npos)
      << text;
  // One SampleFormatter serves every sample of the topic.
  EXPECT_EQ(formatter.format(bytes.data(), bytes.size(), 8), text);
}

/// A struct of the kinds the project's IDL does not use (enum, bitmask,
/// alias, union, map, wchar, wstring, long double, int16, int64, arrays of
/// strings and of two dimensions, sequences of sequences, an empty struct),
/// built at run time.
eprosima::fastrtps::types::DynamicType_ptr other_kinds() {
  namespace ftypes = eprosima::fastrtps::types;
  using ftypes::MemberId;
  auto* f = ftypes::DynamicTypeBuilderFactory::get_instance();
  ftypes::DynamicTypeBuilder_ptr color(f->create_enum_builder());
  color->add_empty_member(0, "RED");
  color->add_empty_member(1, "GREEN");
  color->add_empty_member(2, "BLUE");
  color->set_name("Color");
  ftypes::DynamicTypeBuilder_ptr flags(f->create_bitmask_builder(12));
  flags->add_empty_member(0, "A");
  flags->add_empty_member(3, "B");
  flags->set_name("Flags");
  ftypes::DynamicTypeBuilder_ptr meters(f->create_alias_builder(f->create_float64_type(), "Meters"));
  ftypes::DynamicTypeBuilder_ptr names(f->create_array_builder(f->create_string_type(), {3}));
  ftypes::DynamicTypeBuilder_ptr grid(f->create_array_builder(f->create_float64_type(), {2, 3}));
  ftypes::DynamicTypeBuilder_ptr row(f->create_sequence_builder(f->create_int32_type()));
  ftypes::DynamicTypeBuilder_ptr rows(f->create_sequence_builder(row.get()));
  ftypes::DynamicTypeBuilder_ptr table(f->create_map_builder(f->create_int32_type(), f->create_string_type()));
  ftypes::DynamicTypeBuilder_ptr u(f->create_union_builder(f->create_int32_type()));
  u->add_member(0, "small", f->create_byte_type(), "", {0, 1}, false);
  u->add_member(1, "big", f->create_float64_type(), "", {2}, true);
  u->set_name("U");
  ftypes::DynamicTypeBuilder_ptr inner(f->create_struct_builder());
  inner->add_member(0, "c", color.get());
  inner->add_member(1, "s", f->create_string_type());
  inner->set_name("Inner");
  ftypes::DynamicTypeBuilder_ptr inners(f->create_sequence_builder(inner.get()));
  ftypes::DynamicTypeBuilder_ptr empty(f->create_struct_builder());
  empty->set_name("Empty");
  ftypes::DynamicTypeBuilder_ptr s(f->create_struct_builder());
  MemberId id = 0;
  s->add_member(id++, "b", f->create_bool_type());              // 0
  s->add_member(id++, "i16", f->create_int16_type());           // 1
  s->add_member(id++, "wc", f->create_char16_type());           // 2
  s->add_member(id++, "i64", f->create_int64_type());           // 3
  s->add_member(id++, "ld", f->create_float128_type());         // 4
  s->add_member(id++, "c8", f->create_char8_type());            // 5
  s->add_member(id++, "ws", f->create_wstring_type());          // 6
  s->add_member(id++, "color", color.get());                    // 7
  s->add_member(id++, "dist", meters.get());                    // 8
  s->add_member(id++, "names", names.get());                    // 9
  s->add_member(id++, "grid", grid.get());                      // 10
  s->add_member(id++, "rows", rows.get());                      // 11
  s->add_member(id++, "flags", flags.get());                    // 12
  s->add_member(id++, "table", table.get());                    // 13
  s->add_member(id++, "u", u.get());                            // 14
  s->add_member(id++, "inners", inners.get());                  // 15
  s->add_member(id++, "nothing", empty.get());                  // 16
  s->add_member(id++, "o", f->create_byte_type());              // 17
  s->add_member(id++, "end", f->create_uint64_type());          // 18
  s->set_name("Extras");
  return s->build();
}

/// Sample `v` of other_kinds(), serialized by Fast DDS's DynamicPubSubType.
std::vector<std::uint8_t> other_kinds_sample(const eprosima::fastrtps::types::DynamicType_ptr& type, int v) {
  namespace ftypes = eprosima::fastrtps::types;
  using ftypes::MemberId;
  auto* f = ftypes::DynamicTypeBuilderFactory::get_instance();
  auto* df = ftypes::DynamicDataFactory::get_instance();
  auto* d = df->create_data(type);
  d->set_bool_value(v == 1, 0);
  d->set_int16_value(static_cast<std::int16_t>(-300 * v), 1);
  d->set_char16_value(L'A' + v, 2);
  d->set_int64_value(-(std::int64_t{1} << 40) * v, 3);
  d->set_float128_value(1.25L * v, 4);
  d->set_char8_value(static_cast<char>(-5 * v), 5);
  d->set_wstring_value(v ? L"h\u00e9llo" : L"", 6);
  d->set_enum_value(std::string(v == 2 ? "BLUE" : "GREEN"), 7);
  d->set_float64_value(0.5 * v, 8);
  if (auto* n = d->loan_value(9)) {
    n->set_string_value("n" + std::to_string(v), 0);
    n->set_string_value("yes", 2);
    d->return_loaned_value(n);
  }
  if (auto* g = d->loan_value(10)) {
    for (MemberId i = 0; i < 6; ++i) g->set_float64_value(i + 0.5 * v, i);
    d->return_loaned_value(g);
  }
  if (auto* r = d->loan_value(11)) {
    for (int i = 0; i < v + 1; ++i) {
      MemberId at{};
      r->insert_sequence_data(at);
      if (auto* e = r->loan_value(at)) {
        for (int k = 0; k < i; ++k) {
          MemberId kat{};
          e->insert_int32_value(k * 10, kat);
        }
        r->return_loaned_value(e);
      }
    }
    d->return_loaned_value(r);
  }
  if (auto* fl = d->loan_value(12)) {
    fl->set_bitmask_value(v == 2 ? 0x9u : 0x1u);
    d->return_loaned_value(fl);
  }
  if (auto* t = d->loan_value(13)) {
    for (int i = 0; i < v; ++i) {
      auto* key = df->create_data(f->create_int32_type());
      key->set_int32_value(i, MEMBER_ID_INVALID);
      MemberId kid{}, vid{};
      t->insert_map_data(key, kid, vid);
      if (auto* val = t->loan_value(vid)) {
        val->set_string_value("v" + std::to_string(i), MEMBER_ID_INVALID);
        t->return_loaned_value(val);
      }
    }
    d->return_loaned_value(t);
  }
  if (auto* un = d->loan_value(14)) {
    if (v == 1) un->set_byte_value(7, 0);
    else un->set_float64_value(2.5, 1);
    d->return_loaned_value(un);
  }
  if (auto* is = d->loan_value(15)) {
    for (int i = 0; i < v + 1; ++i) {
      MemberId at{};
      is->insert_sequence_data(at);
      if (auto* e = is->loan_value(at)) {
        e->set_enum_value(std::string(i % 2 ? "RED" : "BLUE"), 0);
        e->set_string_value(std::string(static_cast<std::size_t>(i), 'x'), 1);
        is->return_loaned_value(e);
      }
    }
    d->return_loaned_value(is);
  }
  d->set_byte_value(static_cast<std::uint8_t>(200 + v), 17);
  d->set_uint64_value(0xfeedface00ull + static_cast<unsigned>(v), 18);

  ftypes::DynamicPubSubType dynamic(type);
  eprosima::fastrtps::rtps::SerializedPayload_t payload(dynamic.getSerializedSizeProvider(d)());
  EXPECT_TRUE(dynamic.serialize(d, &payload));
  df->delete_data(d);
  return {payload.data, payload.data + payload.length};
}

TEST(Cdr, KindsTheIdlDoesNotUseReadAsWithDynamicData) {
  const auto type = other_kinds();
  ASSERT_TRUE(type);
  // Members after the union and the map decode right: they were stepped over
  // exactly.
  EXPECT_EQ(topic::format_sample(other_kinds_sample(type, 1), type, 2), R"(b: true
i16: -300
wc: 66
i64: -1099511627776
ld: 1.25
c8: -5
ws: h?llo
color: GREEN
dist: 0.5
names: [3 items] n1, '', ...
grid: [6 items] 0.5, 1.5, ...
rows:
  - []
  - [0]
flags: 0x1
table: <map not shown>
u: <union not shown>
inners:
  - c: BLUE
    s: ''
  - c: RED
    s: x
nothing: {}
o: 201
end: 1094914330113
)");
  EXPECT_EQ(topic::format_sample(other_kinds_sample(type, 2), type, 8), R"(b: false
i16: -600
wc: 67
i64: -2199023255552
ld: 2.5
c8: -10
ws: h?llo
color: BLUE
dist: 1.0
names: [n2, '', 'yes']
grid: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
rows:
  - []
  - [0]
  - [0, 10]
flags: 0x9
table: <map not shown>
u: <union not shown>
inners:
  - c: BLUE
    s: ''
  - c: RED
    s: x
  - c: BLUE
    s: xx
nothing: {}
o: 202
end: 1094914330114
)");
  EXPECT_EQ(topic::format_sample(other_kinds_sample(type, 0), type, 0), R"(b: false
i16: 0
wc: 65
i64: 0
ld: 0.0
c8: 0
ws: ''
color: GREEN
dist: 0.0
names: [3 items] ...
grid: [6 items] ...
rows:  # 1 items, the first 0 shown
flags: 0x1
table: <map not shown>
u: <union not shown>
inners:  # 1 items, the first 0 shown
nothing: {}
o: 200
end: 1094914330112
)");
}

// ---- SampleWriter: YAML to the bytes the generated code writes -------------------

/// `yaml` as tiago_topic pub serializes it for T.
template <class T> std::vector<std::uint8_t> written(const std::string& yaml) {
  const auto type = topic::project_type(dds_name<T>());
  EXPECT_TRUE(type) << dds_name<T>();
  return topic::SampleWriter(type).serialize(yaml);
}

/// The reason SampleWriter gives for `yaml` as a T.
template <class T> std::string refusal(const std::string& yaml) {
  try {
    written<T>(yaml);
  } catch (const topic::TopicError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(CdrWriter, WritesWhatTheGeneratedCodeWritesForTheSameMessage) {
  tiago_msgs::msg::WheelSpeeds wheels;
  wheels.header().frame_id("base_link");
  wheels.header().stamp().sec(3);
  wheels.left(1.5);
  wheels.right(-2.0);
  EXPECT_EQ(written<tiago_msgs::msg::WheelSpeeds>(
                "{header: {stamp: {sec: 3}, frame_id: base_link}, left: 1.5, right: -2}"),
            serialized(wheels));

  tiago_msgs::msg::JointCommand joints;
  joints.name({"arm_1_joint", "torso_lift_joint", "x"});
  joints.position({0.1, 0.25, -3});
  EXPECT_EQ(written<tiago_msgs::msg::JointCommand>(
                "{name: [arm_1_joint, torso_lift_joint, x], position: [0.1, 0.25, -3]}"),
            serialized(joints));

  // Nested structs in a sequence, an octet, a boolean, strings that move
  // what follows off alignment.
  tiago_msgs::msg::NavigateGoal goal;
  goal.goal_id().client("abcde");
  goal.goal_id().seq(7);
  goal.mode(2);
  goal.goal().x(1.0);
  goal.goal().y(-0.5);
  goal.goal().theta(0.3);
  goal.use_final_heading(true);
  goal.path().poses().resize(2);
  goal.path().poses()[0].pose().position().x(1.0);
  goal.path().poses()[0].header().frame_id("w");
  goal.path().poses()[1].pose().position().y(2.0);
  goal.distance(0.4);
  EXPECT_EQ(written<tiago_msgs::msg::NavigateGoal>(
                "goal_id: {client: abcde, seq: 7}\nmode: 2\ngoal: {x: 1.0, y: -0.5, theta: 0.3}\n"
                "use_final_heading: true\n"
                "path: {poses: [{header: {frame_id: w}, pose: {position: {x: 1}}}, {pose: {position: {y: 2}}}]}\n"
                "distance: 0.4\n"),
            serialized(goal));

  // Arrays, and IDL char (ROS 2's int8) as numbers.
  sensor_msgs::msg::CameraInfo info;
  info.k({1, 0, 2, 0, 1, 3, 0, 0, 1});
  info.width(320);
  EXPECT_EQ(written<sensor_msgs::msg::CameraInfo>("{width: 320, k: [1, 0, 2, 0, 1, 3, 0, 0, 1]}"), serialized(info));
  nav_msgs::msg::OccupancyGrid grid;
  grid.data({-1, 0, 100});
  EXPECT_EQ(written<nav_msgs::msg::OccupancyGrid>("{data: [-1, 0, 100]}"), serialized(grid));
  // Nothing given: every member its zero.
  EXPECT_EQ(written<tiago_msgs::msg::NavigateGoal>("{}"), serialized(tiago_msgs::msg::NavigateGoal()));
}

TEST(CdrWriter, AMessageThatDoesNotFitItsTypeIsRefusedNamingTheMember) {
  using tiago_msgs::msg::NavigateGoal;
  EXPECT_EQ(refusal<NavigateGoal>("{goal: {x: 1, z: 2}}"), "goal.z: no such member (the members: x, y, theta)");
  EXPECT_EQ(refusal<NavigateGoal>("{goal: {x: far}}"), "goal.x: expected a number, got 'far'");
  EXPECT_EQ(refusal<NavigateGoal>("{mode: 300}"), "mode: expected an integer in [0, 255], got '300'");
  EXPECT_EQ(refusal<NavigateGoal>("{mode: -1}"), "mode: expected an integer in [0, 255], got '-1'");
  EXPECT_EQ(refusal<NavigateGoal>("{use_final_heading: maybe}"),
            "use_final_heading: expected true or false, got 'maybe'");
  EXPECT_EQ(refusal<NavigateGoal>("{path: {poses: {x: 1}}}"), "path.poses: expected a list");
  EXPECT_EQ(refusal<NavigateGoal>("{goal: [1, 2]}"), "goal: expected a mapping of its members");
  EXPECT_EQ(refusal<NavigateGoal>("[1, 2]"), "(the message): expected a mapping of its members");
  EXPECT_EQ(refusal<sensor_msgs::msg::CameraInfo>("{k: [1, 2]}"), "k: expected a list of 9 items, got 2");
  EXPECT_NE(refusal<NavigateGoal>("{goal: {x: 1").find("the message is not YAML"), std::string::npos);
}

}  // namespace
}  // namespace tiago::dds
