// tiago_navigation in the simulator: tiago_sim, tiago_mapping, tiago_planning
// and tiago_navigation as processes, and this test as the client that sends
// navigate requests, in lockstep. The test reads the simulator's ground
// truth to judge the robot (the robot never does).
#include "common/dds/action.hpp"
#include "common/dds/conversions.hpp"
#include "common/dds/lockstep.hpp"
#include "services/mapping/map_io.hpp"
#include "tests/eval/world_raster.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <signal.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <mutex>

namespace tiago {
namespace {

using namespace std::chrono_literals;
namespace Code = tiago_msgs::msg::ErrorCode_Constants;
namespace Mode = tiago_msgs::msg::NavigateGoal_Constants;
namespace fs = std::filesystem;

const std::string kKitchen = TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml";

/// The four services, each a process with its log in `run`. The
/// simulator's time starts once they and the test's driver have joined.
class Stack {
 public:
  /// With `camera`, tiago_perception too, whose height map the
  /// configuration space holds.
  Stack(int domain, const fs::path& run, const std::string& world, const std::vector<std::string>& mapping_args = {},
        bool camera = false)
      : run_(run) {
    fs::create_directories(run);
    const auto env = test::dds_env(domain, "info");
    const std::string build = TIAGO_BUILD_DIR;
    std::vector<std::string> sim{build + "/simulator/tiago_sim", "--world", world, "--wait-for", camera ? "5" : "4"};
    if (!camera) sim.push_back("--no-camera");
    start("sim", sim, env);
    std::vector<std::string> mapping{build + "/services/mapping/tiago_mapping"};
    mapping.insert(mapping.end(), mapping_args.begin(), mapping_args.end());
    start("mapping", mapping, env);
    start("planning", {build + "/services/planning/tiago_planning"}, env);
    start("navigation", {build + "/services/navigation/tiago_navigation"}, env);
    if (camera) start("perception", {build + "/services/perception/tiago_perception"}, env);
  }
  ~Stack() {
    for (auto it = processes_.rbegin(); it != processes_.rend(); ++it) {
      it->second->signal(SIGINT);
      EXPECT_EQ(it->second->wait(10s), std::optional<int>(0)) << it->first << " did not stop cleanly:\n" << log(it->first);
    }
  }
  std::string log(const std::string& name) const { return test::read_file((run_ / (name + ".log")).string()); }
  std::string logs() const {
    std::string all;
    for (const auto& [name, p] : processes_) all += "---- " + name + ".log\n" + log(name);
    return all;
  }

 private:
  void start(const std::string& name, const std::vector<std::string>& argv,
             const std::map<std::string, std::string>& env) {
    processes_.emplace_back(name, std::make_unique<test::ChildProcess>(argv, env, (run_ / (name + ".log")).string()));
  }
  fs::path run_;
  std::vector<std::pair<std::string, std::unique_ptr<test::ChildProcess>>> processes_;
};

struct TruthSample {
  double t, x, y, yaw;
  std::uint32_t collisions;
};
struct WheelsSample {
  Nanos stamp;
  double left, right;
};

/// The test's lockstep participant: calls `step` on each tick, with the
/// navigate client at hand, and records the ground truth and the wheel
/// commands. `step` returns true once the test has what it needs; time
/// stops there.
class Driver {
 public:
  using Step = std::function<bool(Driver&, Nanos)>;
  Driver(int domain, Step step)
      : step_(std::move(step)), node_("navigation_test", dds::NodeOptions{"shm", domain}) {
    truth_sub_ = node_.subscribe<tiago_msgs::msg::GroundTruth>(
        "sim/ground_truth", dds::Qos::reliable(5), [this](const tiago_msgs::msg::GroundTruth& m) {
          std::lock_guard lock(mutex_);
          truth_.push_back({to_seconds(dds::from_msg(m.header().stamp())), m.robot().position().x(),
                            m.robot().position().y(), dds::yaw_of(m.robot().orientation()), m.collisions()});
        });
    wheels_sub_ = node_.subscribe<tiago_msgs::msg::WheelSpeeds>(
        "cmd/wheels", dds::Qos::reliable(), [this](const tiago_msgs::msg::WheelSpeeds& m) {
          std::lock_guard lock(mutex_);
          wheels_.push_back({dds::from_msg(m.header().stamp()), m.left(), m.right()});
        });
    lockstep_ = std::make_unique<dds::LockstepParticipant>(
        node_, node_.name(), [this](Nanos t) { on_tick(t); }, true,
        [this] { return ready_ && client_->servers() > 0 && truth_sub_->matched() > 0; });
    client_ = std::make_unique<dds::NavigateClient>(node_, "navigate", *lockstep_);
    ready_ = true;
  }
  ~Driver() {
    ready_ = false;
    lockstep_->stop();
    client_.reset();
    lockstep_.reset();
  }
  /// Until `step` said it is done (true), or `limit` of wall time.
  bool wait(std::chrono::seconds limit) { return test::eventually([&] { return done_.load(); }, limit); }

  dds::NavigateClient& client() { return *client_; }
  dds::LockstepParticipant& lockstep() { return *lockstep_; }
  std::vector<TruthSample> truth() const {
    std::lock_guard lock(mutex_);
    return truth_;
  }
  std::vector<WheelsSample> wheels() const {
    std::lock_guard lock(mutex_);
    return wheels_;
  }

 private:
  void on_tick(Nanos t) {
    if (!ready_ || done_) return;
    if (step_(*this, t)) {
      lockstep_->hold();  // time stands still from here
      done_ = true;
    }
  }
  Step step_;
  std::atomic<bool> ready_{false}, done_{false};
  dds::Node node_;
  mutable std::mutex mutex_;
  std::vector<TruthSample> truth_;
  std::vector<WheelsSample> wheels_;
  std::unique_ptr<dds::Subscriber<tiago_msgs::msg::GroundTruth>> truth_sub_;
  std::unique_ptr<dds::Subscriber<tiago_msgs::msg::WheelSpeeds>> wheels_sub_;
  std::unique_ptr<dds::LockstepParticipant> lockstep_;
  std::unique_ptr<dds::NavigateClient> client_;
};

/// Sends `goal` at 1.5 s (the first map is out at 1 s), and stops 0.5 s
/// after its result, when the robot stands still.
struct OneGoal {
  explicit OneGoal(tiago_msgs::msg::NavigateGoal g) : goal(std::move(g)) {}
  tiago_msgs::msg::NavigateGoal goal;
  std::optional<std::uint64_t> seq;
  std::optional<tiago_msgs::msg::NavigateResult> result;
  double sent_at{0}, result_at{0};

  bool operator()(Driver& d, Nanos now) {
    const double t = to_seconds(now);
    if (!seq && t >= 1.5) {
      seq = d.client().send(goal, 120s, &d.lockstep(), dds::Hold::kUntilAccepted);
      sent_at = t;
    }
    if (seq && !result) {
      const auto r = d.client().result(*seq);
      if (r && dds::sent_before(r->goal_id(), now)) {
        result = r;
        result_at = t;
      }
    }
    return result && t >= result_at + 0.5;
  }
};

tiago_msgs::msg::NavigateGoal follow(const std::vector<Eigen::Vector2d>& path, double final_heading) {
  tiago_msgs::msg::NavigateGoal g;
  g.mode(Mode::FOLLOW_PATH);
  g.path(dds::to_path(path, Nanos{0}));
  g.goal().x(path.back().x());
  g.goal().y(path.back().y());
  g.goal().theta(final_heading);
  g.use_final_heading(true);
  return g;
}

double distance_to_path(const std::vector<Eigen::Vector2d>& path, const Eigen::Vector2d& p) {
  double best = INFINITY;
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector2d ab = path[i + 1] - path[i];
    const double u = std::clamp((p - path[i]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    best = std::min(best, (path[i] + u * ab - p).norm());
  }
  return best;
}

double path_length(const std::vector<Eigen::Vector2d>& path) {
  double l = 0;
  for (std::size_t i = 1; i < path.size(); ++i) l += (path[i] - path[i - 1]).norm();
  return l;
}

fs::path run_folder(const std::string& name) {
  const auto run = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(run);
  return run;
}

// East along the counter, then south between the table's chairs and the
// fridge into the south part of the kitchen: 3.3 m with a right-angle turn.
const std::vector<Eigen::Vector2d> kLPath{{0, 0}, {0.7, 0}, {0.7, -2.6}};

/// Drives kLPath in `stack`'s world and checks what every test of an
/// obstacle on it asks: the request succeeded, nothing was touched, and the
/// base stopped within 3 cm of the end. The ground truth, empty if the run
/// did not finish.
std::vector<TruthSample> drive_l_path_untouched(int domain, Stack& stack, std::chrono::seconds limit) {
  OneGoal step{follow(kLPath, 0.0)};
  Driver driver(domain, std::ref(step));
  if (!driver.wait(limit) || !step.result) {
    ADD_FAILURE() << "no result within " << limit.count() << " s\n" << stack.logs();
    return {};
  }
  EXPECT_EQ(step.result->error_code(), Code::OK) << step.result->message() << "\n" << stack.log("navigation");
  auto truth = driver.truth();
  if (truth.empty()) {
    ADD_FAILURE() << "no ground truth";
    return {};
  }
  EXPECT_EQ(truth.back().collisions, 0u) << "touched the obstacle or something else";
  EXPECT_LT(std::hypot(truth.back().x - kLPath.back().x(), truth.back().y - kLPath.back().y()), 0.03);
  return truth;
}

/// The furthest east the base's centre got while its y was within (lo, hi).
double furthest_east(const std::vector<TruthSample>& truth, double lo, double hi) {
  double east = -INFINITY;
  for (const auto& s : truth)
    if (s.y > lo && s.y < hi) east = std::max(east, s.x);
  return east;
}

TEST(NavigationInSimulator, DrivesAnLShapedPathAndStopsWithin3cmFacingTheWayAsked) {
  const auto run = run_folder("nav_l_path");
  Stack stack(test::test_domain(50), run, kKitchen);
  OneGoal step{follow(kLPath, 0.0)};
  Driver driver(test::test_domain(50), std::ref(step));
  ASSERT_TRUE(driver.wait(120s)) << stack.logs();
  ASSERT_TRUE(step.result.has_value());
  EXPECT_EQ(step.result->error_code(), Code::OK) << step.result->message();

  const auto truth = driver.truth();
  ASSERT_FALSE(truth.empty());
  const auto& end = truth.back();
  EXPECT_LT(std::hypot(end.x - 0.7, end.y + 2.6), 0.03) << "ended at (" << end.x << ", " << end.y << ")";
  EXPECT_LT(std::abs(end.yaw), 2.0 * M_PI / 180) << "final heading " << end.yaw;
  EXPECT_EQ(end.collisions, 0u);
  // How closely the base followed the path, while it drove it.
  double sum = 0, max = 0;
  int n = 0;
  for (const auto& s : truth) {
    if (s.t < step.sent_at || s.t > step.result_at) continue;
    const double e = distance_to_path(kLPath, {s.x, s.y});
    sum += e;
    max = std::max(max, e);
    ++n;
  }
  ASSERT_GT(n, 10);
  const double time = step.result_at - step.sent_at, at_limit = path_length(kLPath) / 1.0;
  std::cout << "FIGURE nav_path_error_mean_m " << sum / n << "\nFIGURE nav_path_error_max_m " << max
            << "\nFIGURE nav_time_to_goal_s " << time << " (incl. the final turn)\nFIGURE nav_time_at_1mps_s "
            << at_limit << "\nFIGURE nav_time_ratio " << time / at_limit << "\n";
  EXPECT_LT(max, 0.10) << "strayed from the path";
  if (!HasFailure()) fs::remove_all(run);
}

TEST(NavigationInSimulator, AChairMovedOntoThePathIsNotHitAndTheRobotGoesRoundIt) {
  const auto run = run_folder("nav_chair");
  fs::create_directories(run);
  // The map was made before the chair moved: a perfect one of the kitchen.
  const auto kitchen = sim::load_world(kKitchen);
  const auto info = grid::covering(kitchen.min, kitchen.max, 0.025);
  mapping::save_map(eval::rasterise(kitchen, info, eval::kLidarHeight), run / "prior.yaml");
  // Then a seventh chair stands on the path's second leg.
  YAML::Node world = YAML::LoadFile(kKitchen);
  YAML::Node chair;
  chair["name"] = "chair_moved";
  chair["x"] = 0.45;
  chair["y"] = -1.3;
  chair["yaw"] = 0.0;
  world["chairs"]["places"].push_back(chair);
  std::ofstream(run / "world.yaml") << world;

  Stack stack(test::test_domain(51), run, (run / "world.yaml").string(), {"--load", (run / "prior.yaml").string()});
  const auto truth = drive_l_path_untouched(test::test_domain(51), stack, 120s);
  ASSERT_FALSE(truth.empty());
  // It went round the chair's east side: there is room.
  const double east = furthest_east(truth, -1.4, -1.2);
  EXPECT_GT(east, 0.64 + 0.265) << "passed the chair (legs to x = 0.64) no further east than " << east;
  const auto nav = stack.log("navigation");
  EXPECT_NE(nav.find("is on the path"), std::string::npos) << "saw the chair on its path: " << nav;
  if (!HasFailure()) fs::remove_all(run);
}

// Something the lidar's plane (9.45 cm) passes under, as it passes under
// a chair's seat or a table's top: a box from 0.2 m to 0.7 m up beside the
// path's second leg, 2.5 cm into the footprint's way, between the wall
// and the table's chairs. The head camera sees it from the turn, 1.9 m
// off; its height map puts it in the configuration space and among the
// points navigation checks its path against, and the robot goes west of
// it without touching it. (With the cspace alone, the followed path was
// never checked against it: the robot drove into it, 3 contacts.)
TEST(NavigationInSimulator, AnOverhangTheLidarPassesUnderIsDrivenRoundWithNoContact) {
  const auto run = run_folder("nav_overhang");
  fs::create_directories(run);
  YAML::Node world = YAML::LoadFile(kKitchen);
  world["fixtures"].push_back(YAML::Load("{name: overhang, size: [0.3, 0.4, 0.5], position: [1.09, -2.1, 0.45]}"));
  std::ofstream(run / "world.yaml") << world;
  const double west_face = 1.09 - 0.15, north_face = -1.9, south_face = -2.3, radius = 0.265;
  ASSERT_LT(west_face, kLPath[1].x() + radius) << "the path as given runs the footprint into it";

  Stack stack(test::test_domain(59), run, (run / "world.yaml").string(), {"--save", (run / "map.yaml").string()}, true);
  const auto truth = drive_l_path_untouched(test::test_domain(59), stack, 180s);
  ASSERT_FALSE(truth.empty());
  const double east = furthest_east(truth, south_face - radius, north_face + radius);
  EXPECT_LT(east + radius, west_face) << "the footprint passed under the overhang, to x = " << east + radius;
  const auto nav = stack.log("navigation");
  EXPECT_NE(nav.find("is on the path"), std::string::npos) << "saw the overhang on its path: " << nav;
  if (!HasFailure()) fs::remove_all(run);  // else the saved map_cspace.pgm shows what the layer held
}

// Level 3's moving obstacle: a chair pushed across the path's second leg
// from the fridge's side westwards at 0.5 m/s, from t = 3.5 s to 5.2 s,
// while the robot turns the corner and sets off south (it was at y = -0.10
// when the chair stopped, 1.4 m short of it), to stand where the given
// path runs the footprint into it. The lidar sees it come; the robot goes
// round it (east, towards the fridge: it passed at x = 0.94) and arrives,
// with no contact made by it or by the chair.
TEST(NavigationInSimulator, AChairPushedAcrossThePathWhileTheRobotDrivesIsNotHit) {
  const auto run = run_folder("nav_pushed");
  fs::create_directories(run);
  YAML::Node world = YAML::LoadFile(kKitchen);
  world["chairs"]["places"].push_back(YAML::Load("{name: chair_pushed, x: 1.2, y: -1.5, yaw: 0.0}"));
  world["motions"] = YAML::Load("[{object: chair_pushed, start: 3.5, speed: 0.5, path: [[1.2, -1.5], [0.35, -1.5]]}]");
  std::ofstream(run / "world.yaml") << world;
  const double legs_east = 0.35 + 0.19, radius = 0.265;
  ASSERT_LT(kLPath[1].x() - radius, legs_east) << "where it ends, the path as given runs the footprint into it";

  Stack stack(test::test_domain(62), run, (run / "world.yaml").string());
  const auto truth = drive_l_path_untouched(test::test_domain(62), stack, 120s);
  ASSERT_FALSE(truth.empty());
  const double east = furthest_east(truth, -1.6, -1.4);
  EXPECT_GT(east - radius, legs_east) << "passed where the chair stopped no further east than " << east;
  if (!HasFailure()) fs::remove_all(run);
}

// A path blocked for good: a fence of 4 cm posts, 0.3 m apart, across the
// whole south part of the kitchen, with no way through it and none round.
// The robot stops short of it, touches nothing, and the request fails 10 s
// after it stopped, naming a post. The posts are thin: the scanner, blind
// within 0.2 m of itself, loses the two in front of the robot 9 cm before
// the guard has to stop for them, as a chair's leg was lost at level 3
// (seed 20), and the guard stops for them where it last saw them.
TEST(NavigationInSimulator, APathBlockedForGoodStopsShortOfItAndFailsWithin10sNamingWhatBlocksIt) {
  const auto run = run_folder("nav_blocked");
  fs::create_directories(run);
  YAML::Node world = YAML::LoadFile(kKitchen);
  constexpr double kFenceY = -2.75, kPostHalf = 0.02, kRadius = 0.265;
  std::vector<Eigen::Vector2d> posts;
  for (int i = 0; i < 12; ++i) {
    posts.emplace_back(-2.15 + 0.3 * i, kFenceY);
    YAML::Node post;
    post["name"] = "post_" + std::to_string(i);
    post["size"] = YAML::Load("[0.04, 0.04, 0.5]");
    post["position"] = YAML::Load("[" + std::to_string(posts.back().x()) + ", " + std::to_string(kFenceY) + ", 0.25]");
    world["fixtures"].push_back(post);
  }
  std::ofstream(run / "world.yaml") << world;
  const std::vector<Eigen::Vector2d> path{{0, 0}, {0.7, 0}, {0.7, -3.2}};  // between the posts at x = 0.55 and 0.85

  Stack stack(test::test_domain(63), run, (run / "world.yaml").string());
  OneGoal step{follow(path, -M_PI / 2)};
  Driver driver(test::test_domain(63), std::ref(step));
  ASSERT_TRUE(driver.wait(120s)) << stack.logs();
  ASSERT_TRUE(step.result.has_value());
  EXPECT_EQ(step.result->error_code(), Code::NAV_BLOCKED) << step.result->message();
  double x = 0, y = 0, seconds = 0;
  ASSERT_EQ(std::sscanf(step.result->message().c_str(), "blocked by an obstacle at (%lf, %lf) for %lf s", &x, &y,
                        &seconds),
            3)
      << step.result->message();
  EXPECT_NEAR(y, kFenceY, kPostHalf + 0.01) << "a post";
  EXPECT_LT(std::abs(x - 0.7), 0.15 + kPostHalf + 0.01) << "one of the two in front of the robot";
  const auto truth = driver.truth();
  ASSERT_FALSE(truth.empty());
  EXPECT_EQ(truth.back().collisions, 0u);
  // Where the footprint came closest to a post's box, and when the base stopped.
  double closest = INFINITY, stopped_at = truth.front().t;
  for (const auto& s : truth) {
    for (const auto& p : posts) {
      const Eigen::Vector2d d = (Eigen::Vector2d(s.x, s.y) - p).cwiseAbs() - Eigen::Vector2d::Constant(kPostHalf);
      closest = std::min(closest, d.cwiseMax(0.0).norm() - kRadius);
    }
    if (std::hypot(s.x - truth.back().x, s.y - truth.back().y) > 0.001) stopped_at = s.t;
  }
  EXPECT_GT(closest, 0.0) << "the footprint reached into a post";
  EXPECT_LT(closest, 0.1) << "stopped far short of the fence";
  EXPECT_LE(step.result_at - stopped_at, 10.5) << "failed " << step.result_at - stopped_at << " s after it stopped";
  if (!HasFailure()) fs::remove_all(run);
}

TEST(NavigationInSimulator, ACancelStopsTheWheelsOnTheNextControlTick) {
  const auto run = run_folder("nav_cancel");
  Stack stack(test::test_domain(52), run, kKitchen);
  std::optional<std::uint64_t> seq;
  std::optional<tiago_msgs::msg::NavigateResult> result;
  Nanos cancelled_at{-1}, result_at{-1};
  Driver driver(test::test_domain(52), [&](Driver& d, Nanos t) {
    if (!seq && t >= 1500ms) {
      tiago_msgs::msg::NavigateGoal g;
      g.mode(Mode::DRIVE_STRAIGHT);
      g.distance(1.0);
      seq = d.client().send(g, 60s, &d.lockstep(), dds::Hold::kUntilAccepted);
    }
    if (seq && cancelled_at < Nanos{0} && t >= 2500ms) {
      d.client().cancel(*seq, &d.lockstep());
      cancelled_at = t;
    }
    if (cancelled_at >= Nanos{0} && !result) {
      const auto r = d.client().result(*seq);
      if (r && dds::sent_before(r->goal_id(), t)) {
        result = r;
        result_at = t;
      }
    }
    return result && t >= result_at + 500ms;
  });
  ASSERT_TRUE(driver.wait(120s)) << stack.logs();
  EXPECT_EQ(result->error_code(), Code::CANCELLED) << result->message();
  const auto wheels = driver.wheels();
  const Nanos period = 10ms;  // deploy/config/sim.yaml's control_period
  std::optional<WheelsSample> before, next;
  for (const auto& w : wheels) {
    if (w.stamp == cancelled_at) before = w;
    if (w.stamp == cancelled_at + period) next = w;
    if (w.stamp > cancelled_at) {
      EXPECT_TRUE(w.left == 0 && w.right == 0) << "a wheel turns at " << w.stamp.count();
    }
  }
  ASSERT_TRUE(before.has_value()) << "no command in the tick of the cancel";
  EXPECT_GT(before->left, 1.0) << "the robot was not driving when cancelled";
  ASSERT_TRUE(next.has_value()) << "no command in the tick after the cancel";
  EXPECT_EQ(next->left, 0.0);
  EXPECT_EQ(next->right, 0.0);
  if (!HasFailure()) fs::remove_all(run);
}

// A goal sent while the robot still brakes from a cancelled one waits for
// the wheels to stop, so that its path starts where the robot is: the
// robot does not coast off the new path (into a wall, say).
TEST(NavigationInSimulator, AGoalAfterACancelStartsFromRest) {
  const auto run = run_folder("nav_after_cancel");
  Stack stack(test::test_domain(57), run, kKitchen);
  std::optional<std::uint64_t> first, second;
  std::optional<tiago_msgs::msg::NavigateResult> result;
  Nanos cancelled_at{-1};
  double result_at = 0;
  Driver driver(test::test_domain(57), [&](Driver& d, Nanos t) {
    if (!first && t >= 1500ms) {
      tiago_msgs::msg::NavigateGoal g;
      g.mode(Mode::DRIVE_STRAIGHT);
      g.distance(1.2);
      first = d.client().send(g, 60s, &d.lockstep(), dds::Hold::kUntilAccepted);
    }
    if (first && !second && t >= 3000ms) {
      d.client().cancel(*first, &d.lockstep());
      cancelled_at = t;
      // South, on the L path's second leg: a plan from wherever the robot stops.
      tiago_msgs::msg::NavigateGoal g;
      g.mode(Mode::FOLLOW_PATH);
      g.goal().x(0.7);
      g.goal().y(-0.6);
      second = d.client().send(g, 60s, &d.lockstep(), dds::Hold::kUntilAccepted);
    }
    if (second && !result) {
      const auto r = d.client().result(*second);
      if (r && dds::sent_before(r->goal_id(), t)) {
        result = r;
        result_at = to_seconds(t);
      }
    }
    return result && to_seconds(t) >= result_at + 0.5;
  });
  ASSERT_TRUE(driver.wait(120s)) << stack.logs();
  ASSERT_TRUE(result.has_value());
  EXPECT_EQ(result->error_code(), Code::OK) << result->message() << "\n" << stack.log("navigation");
  // The first command that turns a wheel after the cancel's zero: no
  // sooner than the wheels could stop from the speed they had, at the
  // robot's wheel acceleration limit (5.08 rad/s^2, deploy/robots/tiago.yaml).
  Nanos moved_at{-1};
  double speed = 0;  // rad/s, the left wheel's at the cancel
  bool stopped = false;
  for (const auto& w : driver.wheels()) {
    if (w.stamp <= cancelled_at) {
      speed = std::abs(w.left);
      continue;
    }
    const bool zero = w.left == 0 && w.right == 0;
    if (stopped && !zero) {
      moved_at = w.stamp;
      break;
    }
    stopped = stopped || zero;
  }
  ASSERT_GE(moved_at, Nanos{0}) << "the second goal never drove";
  ASSERT_GT(speed, 2.0) << "the robot was not driving when cancelled";
  EXPECT_GE(to_seconds(moved_at - cancelled_at), speed / 5.08 - 0.02)
      << "the second goal drove while the wheels still turned from the first";
  const auto truth = driver.truth();
  ASSERT_GT(truth.size(), 10u);
  std::optional<TruthSample> at_start;
  for (const auto& s : truth)
    if (s.t <= to_seconds(moved_at)) at_start = s;
  ASSERT_TRUE(at_start);
  EXPECT_GT(at_start->x, 0.6) << "it braked where it was going, east";
  EXPECT_EQ(truth.back().collisions, 0u);
  EXPECT_LT(std::hypot(truth.back().x - 0.7, truth.back().y + 0.6), 0.05);
  if (!HasFailure()) fs::remove_all(run);
}

// A straight drive (the last few centimetres in to a jar or the table)
// ends where it was asked to, not short of it by the position tolerance:
// the arm's IK was chosen for that stand.
TEST(NavigationInSimulator, ADriveStraightEndsWithin5mmOfItsDistance) {
  const auto run = run_folder("nav_straight");
  Stack stack(test::test_domain(58), run, kKitchen);
  tiago_msgs::msg::NavigateGoal g;
  g.mode(Mode::DRIVE_STRAIGHT);
  g.distance(0.45);
  OneGoal one(g);
  std::optional<TruthSample> at_send;
  Driver driver(test::test_domain(58), [&](Driver& d, Nanos t) {
    const bool done = one(d, t);
    if (one.seq && !at_send && !d.truth().empty()) at_send = d.truth().back();
    return done;
  });
  ASSERT_TRUE(driver.wait(120s)) << stack.logs();
  ASSERT_TRUE(one.result.has_value());
  EXPECT_EQ(one.result->error_code(), Code::OK) << one.result->message();
  ASSERT_TRUE(at_send.has_value());
  const auto end = driver.truth().back();  // 0.5 s after the result: standing still
  const double along = (end.x - at_send->x) * std::cos(at_send->yaw) + (end.y - at_send->y) * std::sin(at_send->yaw);
  EXPECT_NEAR(along, 0.45, 0.005) << stack.log("navigation");
  EXPECT_EQ(end.collisions, 0u);
  if (!HasFailure()) fs::remove_all(run);
}

}  // namespace
}  // namespace tiago
