#include "services/navigation/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tiago::navigation {
namespace {

/// A differential-drive robot that does exactly what its wheels say.
struct Kinematic {
  Pose2 pose;
  double r{0.0985}, track{0.4044};
  void step(const WheelSpeeds& w, double dt) {
    const double v = r * (w.left + w.right) / 2, om = r * (w.right - w.left) / track;
    pose.x += v * std::cos(pose.yaw + om * dt / 2) * dt;
    pose.y += v * std::sin(pose.yaw + om * dt / 2) * dt;
    pose.yaw = wrap_angle(pose.yaw + om * dt);
  }
};

struct Run {
  double time{0}, max_cross_track{0}, max_speed{0}, max_accel{0};
  int heading_reversals{0};
  FollowState state{FollowState::kDriving};
  Pose2 end;
  std::vector<Eigen::Vector2d> trace;
  /// How far the robot got past `goal`, reached along `direction`, m.
  double overshoot(const Eigen::Vector2d& goal, const Eigen::Vector2d& direction) const {
    double most = 0;
    for (const auto& p : trace)
      if ((p - goal).dot(direction) > 0) most = std::max(most, (p - goal).norm());
    return most;
  }
};

Run follow(Pose2 start, std::vector<Eigen::Vector2d> path, std::optional<double> heading, double limit_s = 60) {
  const double dt = 0.01;
  FollowerConfig c;
  PathFollower f(c, std::move(path), heading, 0.02);
  Kinematic robot{start};
  Run run;
  WheelSpeeds last;
  double last_turn = 0;
  for (; run.time < limit_s && f.state() != FollowState::kDone; run.time += dt) {
    const WheelSpeeds w = f.update(robot.pose, dt);
    run.max_speed = std::max({run.max_speed, std::abs(w.left), std::abs(w.right)});
    run.max_accel = std::max({run.max_accel, std::abs(w.left - last.left) / dt, std::abs(w.right - last.right) / dt});
    const double turn = w.right - w.left;
    if (f.state() == FollowState::kDriving && std::abs(turn) > 0.5) {
      if (last_turn * turn < 0) ++run.heading_reversals;
      last_turn = turn;
    }
    last = w;
    robot.step(w, dt);
    run.trace.emplace_back(robot.pose.x, robot.pose.y);
    if (run.time > 1.0) run.max_cross_track = std::max(run.max_cross_track, f.cross_track());
  }
  run.state = f.state();
  run.end = robot.pose;
  return run;
}

TEST(SeedControl, IsTheCourseProjectsFormula) {
  ControllerConfig c;
  const Pose2 pose{1, 1, 0.3};
  const Eigen::Vector2d target(1.5, 1.2);
  const double rho = std::hypot(0.5, 0.2), alpha = std::atan2(0.2, 0.5) - 0.3;
  const auto w = seed_control(pose, target, c);
  EXPECT_NEAR(w.left, -4 * alpha + 2 * rho, 1e-12);
  EXPECT_NEAR(w.right, 4 * alpha + 2 * rho, 1e-12);
  const auto far = seed_control(pose, {10, 1}, c);
  EXPECT_DOUBLE_EQ(far.left, 6.28) << "clamped to the wheel limit";
}

TEST(SeedControl, AlphaIsTheShortWayRound) {
  ControllerConfig c;
  // Target behind and slightly left: alpha near +pi, never near -pi - eps.
  const auto w = seed_control({0, 0, 0}, {-1, 0.01}, c, 0.0);
  EXPECT_GT(w.right, 0);
  EXPECT_LT(w.left, 0);
  EXPECT_NEAR(wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(wrap_angle(-3 * M_PI / 2), M_PI / 2, 1e-12);
}

TEST(PathFollower, ReachesAPointFromAnyHeadingWithoutOscillating) {
  for (int k = 0; k < 16; ++k) {
    const double yaw = -M_PI + k * (2 * M_PI / 16);
    const auto run = follow({0, 0, yaw}, {{0, 0}, {1.5, 0.5}}, std::nullopt);
    ASSERT_EQ(run.state, FollowState::kDone) << "heading " << yaw;
    EXPECT_LT(std::hypot(run.end.x - 1.5, run.end.y - 0.5), 0.03) << "heading " << yaw;
    EXPECT_LE(run.heading_reversals, 1) << "heading " << yaw;
    EXPECT_LT(run.time, 15) << "heading " << yaw;
  }
}

TEST(PathFollower, FollowsAnLShapedPathCloselyAndEndsAtTheRequestedHeading) {
  const auto run = follow({0, 0, 0}, {{0, 0}, {2, 0}, {2, 1.5}}, M_PI / 2);
  ASSERT_EQ(run.state, FollowState::kDone);
  EXPECT_LT(std::hypot(run.end.x - 2, run.end.y - 1.5), 0.03);
  EXPECT_LT(std::abs(wrap_angle(run.end.yaw - M_PI / 2)), 2 * M_PI / 180);
  EXPECT_LT(run.max_cross_track, 0.12) << "the corner is cut by at most a little";
  // 3.5 m at 1 m/s is 3.5 s. Speeding up twice (1 s each at the wheels'
  // acceleration limit), braking for the corner and for the end, and the
  // quarter turn in place there add about 5 s.
  EXPECT_LT(run.time, 10);
}

// A planned path turns round an obstacle in several small corners, none
// sharp alone: the robot must slow for the turn they make together (level
// 1, seed 16: a right angle in 15-degree steps taken at 0.9 m/s, 0.28 m
// off the path and into a chair's leg).
TEST(PathFollower, SlowsForATurnMadeOfManySmallCorners) {
  std::vector<Eigen::Vector2d> path{{0, 0}, {2.5, 0}};
  const double radius = 0.25;
  for (int k = 1; k <= 6; ++k) {
    const double a = k * M_PI / 12;  // 15 degrees a step, to the right
    path.emplace_back(2.5 + radius * std::sin(a), -radius * (1 - std::cos(a)));
  }
  path.emplace_back(2.75, -0.6);
  const auto run = follow({0, 0, 0}, path, -M_PI / 2);
  ASSERT_EQ(run.state, FollowState::kDone);
  EXPECT_LT(std::hypot(run.end.x - 2.75, run.end.y + 0.6), 0.03);
  EXPECT_LT(run.max_cross_track, 0.06) << "the turn is taken slowly enough to follow it";
}

// Near the end of a path the steering point is the goal itself, so a few
// centimetres off the path make a large heading error just as the robot
// must brake. Braking has the first claim on the wheels then: with
// steering first, the robot rolled on at 0.33 m/s past the goal and 18 cm
// into a cabinet (level 1, seed 39; level 2, seed 27 into a table leg).
TEST(PathFollower, NeverRollsPastTheEndOfThePath) {
  double worst = 0;
  for (const double turn : {-0.6, -0.4, -0.2, 0.2, 0.4, 0.6})
    for (const double last : {0.1, 0.16, 0.25})
      for (const double heading : {-0.4, 0.0, 0.4}) {
        const Eigen::Vector2d corner(1.5, 0), direction(std::cos(turn), std::sin(turn));
        const Eigen::Vector2d goal = corner + last * direction;
        const auto run = follow({0, 0, heading}, {{0, 0}, corner, goal}, std::nullopt);
        ASSERT_EQ(run.state, FollowState::kDone);
        worst = std::max(worst, run.overshoot(goal, direction));
      }
  EXPECT_LT(worst, 0.04) << "m past the end of the path at most";
}

TEST(PathFollower, RespectsTheWheelSpeedAndAccelerationLimits) {
  const auto run = follow({0, 0, 2.5}, {{0, 0}, {3, 0}, {3, -2}, {0, -2}}, 0.0);
  ASSERT_EQ(run.state, FollowState::kDone);
  FollowerConfig c;
  EXPECT_LE(run.max_speed, c.controller.max_wheel_speed + 1e-9);
  EXPECT_LE(run.max_accel, c.max_wheel_acceleration + 1e-6);
}

TEST(PathFollower, AFinalTurnClosesWithinTwoDegrees) {
  const auto run = follow({0, 0, 0}, {{0, 0}, {0.01, 0}}, -2.0);
  ASSERT_EQ(run.state, FollowState::kDone);
  EXPECT_LT(std::abs(wrap_angle(run.end.yaw + 2.0)), 2 * M_PI / 180);
}

}  // namespace
}  // namespace tiago::navigation
