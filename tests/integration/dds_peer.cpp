// tiago_dds_peer: the other process of the DDS integration tests. Each
// subcommand plays one side of a test and exits 0 when its part went well.
#include "common/dds/action.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"

#include <algorithm>
#include <cstdio>

using namespace std::chrono_literals;
using namespace tiago;
using namespace tiago::dds;

namespace {

/// The pixel pattern of image `seq`, so the receiver can check every byte.
std::uint8_t pixel(std::uint32_t seq, std::size_t i) { return static_cast<std::uint8_t>((i * 7 + seq * 13) & 0xff); }

int publish_images(Node& node, int count) {
  auto pub = node.publisher<sensor_msgs::msg::Image>("test/image", Qos::reliable(count));
  if (!pub->wait_for_subscribers(1, 10s)) {
    log::error("no subscriber for test/image");
    return 1;
  }
  sensor_msgs::msg::Image img;
  img.width(640);
  img.height(480);
  img.encoding("rgb8");
  img.step(640 * 3);
  img.data().resize(640 * 480 * 3);
  for (int seq = 0; seq < count; ++seq) {
    img.header().frame_id(std::to_string(seq));
    for (std::size_t i = 0; i < img.data().size(); ++i) img.data()[i] = pixel(seq, i);
    if (!pub->publish(img)) {
      log::error("write of image {} failed", seq);
      return 1;
    }
    std::this_thread::sleep_for(33ms);  // 30 Hz, like a camera
  }
  return pub->wait_for_acknowledgments(10s) ? 0 : 1;
}

int latched_map(Node& node) {
  auto pub = node.publisher<nav_msgs::msg::OccupancyGrid>("map", Qos::latched());
  nav_msgs::msg::OccupancyGrid map;
  map.info().width(180);
  map.info().height(150);
  map.info().resolution(0.025f);
  map.data().assign(180 * 150, 0);
  map.data()[42] = 100;
  pub->publish(map);
  std::printf("PUBLISHED\n");
  std::fflush(stdout);
  while (!shutdown::wait_for(100ms)) {}
  return 0;
}

/// Answers plan goals with a straight path; a silent one takes them and
/// never answers (a server that dies while serving).
int plan_server(Node& node, bool silent) {
  PlanServer server(node, "plan", [silent](PlanServer& server, const tiago_msgs::msg::PlanGoal& g) {
    if (silent) return;
    tiago_msgs::msg::PlanResult r;
    r.goal_id() = g.goal_id();
    r.error_code(ErrorCode::OK);
    r.message("from pid " + std::to_string(::getpid()));
    geometry_msgs::msg::PoseStamped p;
    p.pose().position().x(g.start().x());
    r.path().poses().push_back(p);
    p.pose().position().x(g.goal().x());
    r.path().poses().push_back(p);
    r.length(g.goal().x() - g.start().x());
    server.send_result(r);
  });
  while (!shutdown::wait_for(100ms)) {}
  return 0;
}

int heartbeat(Node& node) {
  auto pub = node.publisher<tiago_msgs::msg::Blob>("test/heartbeat", Qos::sensor());
  tiago_msgs::msg::Blob b;
  while (!shutdown::wait_for(50ms)) {
    b.seq(b.seq() + 1);
    pub->publish(b);
  }
  return 0;
}

/// A 360-beam sweep on scan at 10 Hz (steady, not drifting), like a lidar.
int scan(Node& node) {
  auto pub = node.publisher<sensor_msgs::msg::LaserScan>("scan", Qos::sensor());
  sensor_msgs::msg::LaserScan s;
  s.header().frame_id("base_laser");
  s.angle_min(-1.5f);
  s.angle_max(1.5f);
  s.angle_increment(3.0f / 360);
  s.scan_time(0.1f);
  s.range_min(0.05f);
  s.range_max(10.0f);
  s.ranges().assign(360, 2.5f);
  auto next = std::chrono::steady_clock::now();
  for (std::int32_t seq = 0;; ++seq) {
    s.header().stamp().sec(seq / 10);
    s.header().stamp().nanosec(static_cast<std::uint32_t>(seq % 10) * 100'000'000u);
    pub->publish(s);
    next += 100ms;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next - std::chrono::steady_clock::now());
    if (shutdown::wait_for(std::max(left, 0ms))) return 0;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plays the remote side of the DDS integration tests (domain from TIAGO_DOMAIN_ID)."};
  app.require_subcommand(1);
  int count = 20;
  auto* images = app.add_subcommand("images", "publish COUNT 640x480 RGB images on test/image at 30 Hz");
  images->add_option("--count", count, "number of images")->check(CLI::Range(1, 1000));
  auto* map = app.add_subcommand("latched-map", "publish one latched map on map, then wait for SIGTERM");
  auto* plan = app.add_subcommand("plan-server", "answer plan requests until SIGTERM");
  bool silent = false;
  plan->add_flag("--silent", silent, "take every request and never answer it");
  auto* beat = app.add_subcommand("heartbeat", "publish on test/heartbeat at 20 Hz until SIGTERM");
  auto* laser = app.add_subcommand("scan", "publish a 360-beam LaserScan on scan at 10 Hz until SIGTERM");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_dds_peer", [&] {
    Node node("dds_peer");
    if (*images) return publish_images(node, count);
    if (*map) return latched_map(node);
    if (*plan) return plan_server(node, silent);
    if (*beat) return heartbeat(node);
    if (*laser) return scan(node);
    return 2;
  });
}
