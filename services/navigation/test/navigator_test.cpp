// The Navigator on a kinematic robot, with the real planner on a known
// map: what a navigate request does from start to result, without DDS.
#include "services/navigation/navigator.hpp"

#include "services/mapping/cspace.hpp"
#include "services/planning/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace tiago::navigation {
namespace {

constexpr RobotLimits kTiago{0.0985, 0.4044, 0.265, 5.08};
constexpr Nanos kTick{10'000'000};  // 10 ms, the simulator's control period

/// A 4 m x 3 m room with walls; `box` adds a 0.3 m square obstacle centred there.
grid::OccupancyGrid room(std::optional<Eigen::Vector2d> box = std::nullopt) {
  grid::OccupancyGrid map(grid::covering({-0.5, -1.5}, {3.5, 1.5}, 0.025), grid::kFree);
  for (int i = 0; i < static_cast<int>(map.data.size()); ++i) {
    const auto p = map.info.centre(map.info.cell(i));
    const bool wall = p.x() < -0.45 || p.x() > 3.45 || std::abs(p.y()) > 1.45;
    const bool in_box = box && (p - *box).cwiseAbs().maxCoeff() < 0.15;
    if (wall || in_box) map.data[static_cast<std::size_t>(i)] = grid::kOccupied;
  }
  return map;
}

/// The world around the Navigator: a robot whose wheels follow their
/// command within their acceleration limit, a planner answering on the
/// next tick, a lidar that sees `points`.
struct World : Port {
  Pose2 pose;
  WheelSpeeds command;
  WheelRamp motors{kTiago.wheel_brake, 10.15};
  std::vector<Result> results;
  int feedbacks{0};
  std::vector<PlanRequest> plans;
  std::optional<std::pair<std::uint64_t, PlanReply>> reply;
  Nanos now{0};
  grid::OccupancyGrid cspace;
  planning::Planner planner;
  std::vector<Eigen::Vector2d> points;
  std::vector<Eigen::Vector2d> unseen;  ///< returns the lidar saw and is blind to now
  double closest{INFINITY};  ///< m between the footprint and the nearest point, over the run
  double fastest{0};         ///< rad/s, the fastest wheel command so far

  explicit World(const grid::OccupancyGrid& map) {
    mapping::InflationConfig inflation;
    inflation.margin = 0.08;
    cspace = mapping::inflate(map, inflation);
  }
  void wheels(const WheelSpeeds& w) override {
    command = w;
    fastest = std::max({fastest, std::abs(w.left), std::abs(w.right)});
  }
  void result(const Result& r) override { results.push_back(r); }
  void feedback(const Feedback&) override { ++feedbacks; }
  std::uint64_t plan(const PlanRequest& r) override {
    plans.push_back(r);
    planning::PlanRequest q;
    q.start = r.start;
    q.goal = r.goal;
    q.through_unknown = r.through_unknown;
    const auto out = planner.plan(cspace, q);
    reply = {{plans.size(), PlanReply{out.error == planning::PlanError::kOk, static_cast<int>(out.error),
                                      out.message, out.path}}};
    return plans.size();
  }
  std::optional<PlanReply> plan_reply(std::uint64_t seq, Nanos) override {
    if (!reply || reply->first != seq) return std::nullopt;
    auto r = std::move(reply->second);
    reply.reset();
    return r;
  }
  Measured measured() const {
    const auto& w = motors.last();
    const double v = kTiago.wheel_radius * (w.left + w.right) / 2;
    const double omega = kTiago.wheel_radius * (w.right - w.left) / kTiago.wheel_separation;
    return {pose, std::pair{v, omega}};
  }
  /// Runs `nav` until it has a result or `limit` s pass.
  void run(Navigator& nav, double limit = 60) {
    const std::size_t before = results.size();
    for (const Nanos end = now + from_seconds(limit); results.size() == before && now < end; now += kTick) {
      nav.tick(now, measured(), points.empty() ? nullptr : &points, unseen.empty() ? nullptr : &unseen);
      const double dt = to_seconds(kTick);
      motors.apply(command, dt);
      const auto [v, omega] = *measured().odometry;
      pose.x += v * std::cos(pose.yaw + omega * dt / 2) * dt;
      pose.y += v * std::sin(pose.yaw + omega * dt / 2) * dt;
      pose.yaw = wrap_angle(pose.yaw + omega * dt);
      for (const auto* seen : {&points, &unseen})
        for (const auto& p : *seen)
          closest = std::min(closest, (p - Eigen::Vector2d(pose.x, pose.y)).norm() - kTiago.footprint_radius);
    }
  }
};

Request straight_by(double distance, std::string id = "straight") {
  Request r;
  r.id = std::move(id);
  r.mode = Request::Mode::kDriveStraight;
  r.distance = distance;
  return r;
}

Request go_to(double x, double y, std::string id = "goal") {
  Request r;
  r.id = std::move(id);
  r.mode = Request::Mode::kFollowPath;
  r.goal = {x, y, 0};
  return r;
}

TEST(Navigator, PlansToAGoalAndDrivesThereThenSaysSo) {
  World world(room());
  Navigator nav({}, kTiago, world);
  ASSERT_TRUE(nav.offer(go_to(2.5, 0.8), world.now, world.measured()));
  world.run(nav);
  ASSERT_EQ(world.results.size(), 1u);
  const auto& r = world.results.back();
  EXPECT_EQ(r.status, Result::Status::kOk) << r.message;
  EXPECT_EQ(r.id, "goal");
  EXPECT_EQ(world.plans.size(), 1u) << "nothing in the way: one plan";
  EXPECT_LT(std::hypot(world.pose.x - 2.5, world.pose.y - 0.8), 0.03);
  EXPECT_NEAR(r.distance_driven, std::hypot(2.5, 0.8), 0.1);
  EXPECT_GT(world.feedbacks, 0);
  EXPECT_DOUBLE_EQ(world.command.left, 0) << "the wheels are told to stop at the end";
  EXPECT_EQ(nav.served(), 1u);
}

TEST(Navigator, AGoalThePlannerCannotReachFailsWithThePlannersReason) {
  World world(room());
  Navigator nav({}, kTiago, world);
  nav.offer(go_to(5.0, 0.0), world.now, world.measured());  // outside the room
  world.run(nav, 5);
  ASSERT_EQ(world.results.size(), 1u);
  EXPECT_EQ(world.results[0].status, Result::Status::kPlanFailed);
  EXPECT_NE(world.results[0].plan_code, 0);
  EXPECT_NE(world.results[0].message.find("planning failed"), std::string::npos) << world.results[0].message;
}

TEST(Navigator, SomethingOnThePathThatTheMapLacksIsDrivenRoundAfterANewPlan) {
  // The lidar sees a box on the straight line that the map does not hold;
  // once the map holds it too, the new path goes round it.
  World world(room());
  const Eigen::Vector2d box(1.5, 0.0);
  for (double u = -0.15; u <= 0.15; u += 0.02)
    for (const Eigen::Vector2d& d : {Eigen::Vector2d(u, -0.15), Eigen::Vector2d(u, 0.15),
                                     Eigen::Vector2d(-0.15, u), Eigen::Vector2d(0.15, u)})
      world.points.push_back(box + d);
  Navigator nav({}, kTiago, world);
  nav.offer(go_to(3.0, 0.0), world.now, world.measured());
  world.cspace = World(room(box)).cspace;  // the map has it by the first replan
  world.run(nav);
  ASSERT_EQ(world.results.size(), 1u);
  EXPECT_EQ(world.results[0].status, Result::Status::kOk) << world.results[0].message;
  EXPECT_GE(world.plans.size(), 2u) << "the box seen on the path asked for a new path";
  EXPECT_GT(world.closest, 0.0) << "the footprint never touched the box";
}

TEST(Navigator, AnEndThatTurnsOutBesideAWallMovesToWhereTheRobotFits) {
  // Exploration plans through unseen floor: the end of the path was chosen
  // before the lidar saw the wall 0.29 m from it. The base would fit there;
  // the tucked arm, reaching 0.405 m from the base centre, would not.
  grid::OccupancyGrid walled = room();
  for (int i = 0; i < static_cast<int>(walled.data.size()); ++i)
    if (std::abs(walled.info.centre(walled.info.cell(i)).x() - 2.1) < 0.1)
      walled.data[static_cast<std::size_t>(i)] = grid::kOccupied;
  World world(room());
  for (double y = -1.45; y <= 1.45; y += 0.02) world.points.emplace_back(2.0, y);
  Navigator nav({}, kTiago, world);
  nav.offer(go_to(1.71, 0.0), world.now, world.measured());
  world.cspace = World(walled).cspace;  // the map has the wall by the first replan
  world.run(nav);
  ASSERT_EQ(world.results.size(), 1u);
  EXPECT_EQ(world.results[0].status, Result::Status::kOk) << world.results[0].message;
  EXPECT_GE(world.plans.size(), 2u);
  EXPECT_GT(2.0 - world.pose.x, 0.33) << "the robot stops where the planner moved the end to, clear of the "
                                          "wall by the cspace's margin, not 0.29 m from it";
}

TEST(Navigator, AnEndBesideAWallWithNoFreeCellNearItFailsWithWhereAndWhy) {
  // As above, but the map by the first replan has no free cell within the
  // planner's goal tolerance of the end: the request fails, saying what
  // blocks the end and why no new path was found.
  grid::OccupancyGrid walled = room();
  for (int i = 0; i < static_cast<int>(walled.data.size()); ++i)
    if (walled.info.centre(walled.info.cell(i)).x() > 1.3) walled.data[static_cast<std::size_t>(i)] = grid::kOccupied;
  World world(room());
  for (double y = -1.45; y <= 1.45; y += 0.02) world.points.emplace_back(2.0, y);
  Navigator nav({}, kTiago, world);
  nav.offer(go_to(1.71, 0.0), world.now, world.measured());
  world.cspace = World(walled).cspace;
  world.run(nav);
  ASSERT_EQ(world.results.size(), 1u);
  const auto& r = world.results[0];
  EXPECT_EQ(r.status, Result::Status::kPlanFailed) << r.message;
  double x = 0, y = 0;
  ASSERT_EQ(std::sscanf(r.message.c_str(), "something at (%lf, %lf) blocks the end of the path", &x, &y), 2) << r.message;
  EXPECT_NEAR(x, 2.0, 0.01);
  EXPECT_NEAR(y, 0.0, 0.03);
  EXPECT_NE(r.message.find("planning failed: "), std::string::npos) << r.message;
  EXPECT_LT(world.pose.x, 1.3) << "stopped where the map is still free";
  EXPECT_GT(world.closest, 0.0);
}

TEST(Navigator, AWayBlockedForGoodStopsBeforeTheObstacleAndFailsAsBlocked) {
  // A wall across the room that neither the map nor any new path knows of:
  // the guard stops the robot short of it and the request ends blocked.
  World world(room());
  for (double y = -1.45; y <= 1.45; y += 0.02) world.points.emplace_back(1.5, y);
  Navigator nav({}, kTiago, world);
  nav.offer(go_to(3.0, 0.0), world.now, world.measured());
  world.run(nav, 40);
  ASSERT_EQ(world.results.size(), 1u);
  EXPECT_EQ(world.results[0].status, Result::Status::kBlocked) << world.results[0].message;
  // "blocked by an obstacle at (1.50, y) for 10.0 s": where, and how long.
  double x = 0, y = 0, seconds = 0;
  ASSERT_EQ(std::sscanf(world.results[0].message.c_str(), "blocked by an obstacle at (%lf, %lf) for %lf s", &x, &y,
                        &seconds),
            3)
      << world.results[0].message;
  EXPECT_NEAR(x, 1.5, 0.01);
  EXPECT_LT(std::abs(y - world.pose.y), kTiago.footprint_radius);
  EXPECT_NEAR(seconds, NavigationConfig{}.blocked_timeout, 0.1);
  EXPECT_GT(world.closest, 0.0) << "stopped before contact";
  EXPECT_LT(world.pose.x, 1.5 - kTiago.footprint_radius);
}

TEST(Navigator, ANewRequestWhileTheRobotRollsEndsTheOldOneAndWaitsForRest) {
  World world(room());
  Navigator nav({}, kTiago, world);
  nav.offer(go_to(3.0, 0.0, "first"), world.now, world.measured());
  world.run(nav, 2.0);  // under way
  ASSERT_TRUE(world.results.empty());
  EXPECT_FALSE(nav.offer(go_to(0.0, 0.0, "second"), world.now, world.measured()));
  ASSERT_EQ(world.results.size(), 1u);
  EXPECT_EQ(world.results[0].id, "first");
  EXPECT_EQ(world.results[0].status, Result::Status::kCancelled);
  EXPECT_EQ(world.results[0].message, "preempted by second");
  EXPECT_FALSE(nav.active());
  // The wheels stop; once the robot is at rest the new request starts.
  for (int i = 0; i < 300 && !nav.offer(go_to(0.0, 0.0, "second"), world.now, world.measured()); ++i)
    world.run(nav, 0.01);
  EXPECT_TRUE(nav.active());
}

TEST(Navigator, BadRequestsAreRefusedWithTheirReason) {
  World world(room());
  Navigator nav({}, kTiago, world);
  Request r = go_to(std::numeric_limits<double>::quiet_NaN(), 0);
  nav.offer(r, world.now, world.measured());
  nav.offer(straight_by(2.5, "far"), world.now, world.measured());
  Request odd;
  odd.id = "odd";
  odd.mode = Request::Mode::kUnknown;
  odd.raw_mode = 9;
  nav.offer(odd, world.now, world.measured());
  // A tolerance or a speed that would mean something else than asked
  // (NaN and negative values fell back to the configured ones).
  Request loose = go_to(1, 0, "loose");
  loose.position_tolerance = std::numeric_limits<double>::quiet_NaN();
  nav.offer(loose, world.now, world.measured());
  Request turn = go_to(1, 0, "turn");
  turn.heading_tolerance = -0.1;
  nav.offer(turn, world.now, world.measured());
  Request fast = go_to(1, 0, "fast");
  fast.max_speed = std::numeric_limits<double>::infinity();
  nav.offer(fast, world.now, world.measured());
  ASSERT_EQ(world.results.size(), 6u);
  EXPECT_EQ(world.results[0].message, "a goal value is not finite");
  EXPECT_EQ(world.results[1].message, "drive straight: at most 2 m");
  EXPECT_EQ(world.results[2].message, "unknown mode 9");
  EXPECT_EQ(world.results[3].message, "position_tolerance nan m: expected 0 (the configured one) or more");
  EXPECT_EQ(world.results[4].message, "heading_tolerance -0.1 rad: expected 0 (the configured one) or more");
  EXPECT_EQ(world.results[5].message, "max_speed inf m/s: expected 0 (the configured one) or more");
  for (const auto& res : world.results) EXPECT_EQ(res.status, Result::Status::kInvalidGoal);
  EXPECT_TRUE(world.plans.empty());
}

TEST(Navigator, ARequestsMaxSpeedBoundsEveryWheelCommand) {
  for (const double max_speed : {0.0, 0.2}) {
    World world(room());
    Navigator nav({}, kTiago, world);
    Request r = go_to(2.5, 0.8);
    r.max_speed = max_speed;
    nav.offer(r, world.now, world.measured());
    world.run(nav);
    ASSERT_EQ(world.results.size(), 1u);
    EXPECT_EQ(world.results[0].status, Result::Status::kOk) << world.results[0].message;
    if (max_speed == 0) {
      EXPECT_GT(world.fastest * kTiago.wheel_radius, 0.4) << "the configured limit is well above 0.2 m/s";
    } else {
      EXPECT_LE(world.fastest * kTiago.wheel_radius, max_speed + 1e-9);
    }
    // Driving straight and turning on the spot keep to their request's limit too.
    Request straight = straight_by(-0.5, "straight");
    Request turn;
    turn.id = "turn";
    turn.mode = Request::Mode::kTurnTo;
    turn.goal.yaw = -1.5;
    for (Request* q : {&straight, &turn}) {
      q->max_speed = max_speed;
      world.run(nav, 1.0);  // comes to rest
      world.fastest = 0;
      ASSERT_TRUE(nav.offer(*q, world.now, world.measured()));
      world.run(nav, 10);
      EXPECT_EQ(world.results.back().status, Result::Status::kOk) << world.results.back().message;
      if (max_speed > 0) {
        EXPECT_LE(world.fastest * kTiago.wheel_radius, max_speed + 1e-9) << q->id;
      } else {
        EXPECT_GT(world.fastest * kTiago.wheel_radius, 0.2) << q->id;
      }
    }
    EXPECT_EQ(world.results.size(), 3u);
  }
}

TEST(Navigator, NoPoseYetFailsTheRequestAtOnce) {
  World world(room());
  Navigator nav({}, kTiago, world);
  nav.offer(go_to(1, 0), world.now, Measured{});
  ASSERT_EQ(world.results.size(), 1u);
  EXPECT_EQ(world.results[0].status, Result::Status::kNoPose);
}

TEST(Navigator, DrivesStraightAndTurnsInPlace) {
  World world(room());
  Navigator nav({}, kTiago, world);
  nav.offer(straight_by(0.5), world.now, world.measured());
  world.run(nav, 10);
  ASSERT_EQ(world.results.size(), 1u);
  EXPECT_EQ(world.results[0].message, "drove straight");
  world.run(nav, 1.0);  // comes to rest
  EXPECT_NEAR(world.pose.x, 0.5, 0.01);
  Request turn;
  turn.id = "turn";
  turn.mode = Request::Mode::kTurnTo;
  turn.goal.yaw = 1.5;
  ASSERT_TRUE(nav.offer(turn, world.now, world.measured()));
  world.run(nav, 10);
  ASSERT_EQ(world.results.size(), 2u);
  EXPECT_EQ(world.results[1].message, "turned");
  EXPECT_NEAR(world.pose.yaw, 1.5, 0.04);
}

// A chair leg in the scanner's blind patch (level 3, seed 20): the guard
// stops before it. A plinth return 2 cm beyond a stand pose (one 4 cm from
// the plinth, kCloseClearance, seen 2 cm near) does not stop the
// approach.
TEST(Navigator, DrivingStraightStopsBeforeWhatTheLidarCanNoLongerSeeButNotShortOfAPoseBesideIt) {
  const Request straight = straight_by(0.5, "in");
  World leg(room());
  leg.unseen = {{0.6, 0.05}};
  Navigator nav({}, kTiago, leg);
  nav.offer(straight, leg.now, leg.measured());
  leg.run(nav, 15);
  ASSERT_EQ(leg.results.size(), 1u);
  EXPECT_EQ(leg.results[0].status, Result::Status::kBlocked) << leg.results[0].message;
  EXPECT_GT(leg.closest, 0.0) << "stopped before contact";
  World plinth(room());
  for (double y = -0.3; y <= 0.3; y += 0.02) plinth.unseen.emplace_back(0.5 + kTiago.footprint_radius + 0.02, y);
  Navigator in({}, kTiago, plinth);
  in.offer(straight, plinth.now, plinth.measured());
  plinth.run(in, 15);
  ASSERT_EQ(plinth.results.size(), 1u);
  EXPECT_EQ(plinth.results[0].message, "drove straight");
  plinth.run(in, 1.0);  // comes to rest
  EXPECT_NEAR(plinth.pose.x, 0.5, 0.01);
  EXPECT_GT(plinth.closest, 0.0);
}

TEST(Navigator, ACancelOfTheActiveRequestStopsTheWheelsAndOthersAreIgnored) {
  World world(room());
  Navigator nav({}, kTiago, world);
  nav.offer(go_to(3.0, 0.0), world.now, world.measured());
  world.run(nav, 2.0);
  nav.cancel("another", world.now, world.measured());
  EXPECT_TRUE(world.results.empty());
  nav.cancel("goal", world.now, world.measured());
  ASSERT_EQ(world.results.size(), 1u);
  EXPECT_EQ(world.results[0].status, Result::Status::kCancelled);
  EXPECT_DOUBLE_EQ(world.command.left, 0);
  EXPECT_DOUBLE_EQ(world.command.right, 0);
}

}  // namespace
}  // namespace tiago::navigation
