#include "services/navigation/obstacle_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tiago::navigation {
namespace {

/// A sweep from a lidar at the base's centre that sees one wall across its
/// path, `d` m ahead of the lidar, as points in the base frame.
std::vector<Eigen::Vector2d> wall_ahead(double d) {
  mapping::Scan s;
  s.angle_min = -2.0;
  s.angle_increment = 4.0 / 400;
  s.range_min = 0.05;
  s.range_max = 5.6;
  for (int i = 0; i <= 400; ++i) {
    const double a = s.angle_min + i * s.angle_increment;
    s.ranges.push_back(std::cos(a) > 1e-6 ? static_cast<float>(d / std::cos(a)) : INFINITY);
  }
  return scan_points(s, {}, {0, 0});
}

GuardConfig centred() { return {}; }

TEST(ObstacleGuard, ClearanceIsTheGapBetweenFootprintAndWallLessTheMargin) {
  const auto c = centred();
  EXPECT_NEAR(clearance_ahead(wall_ahead(1.0), c), 1.0 - 0.265 - 0.02, 1e-3);
}

TEST(ObstacleGuard, AllowsOnlyASpeedItCanBrakeFromBeforeTheObstacle) {
  const auto c = centred();
  const auto scan = wall_ahead(0.6);  // 0.315 m of clearance
  const double v = safe_speed(scan, 10, c);
  EXPECT_NEAR(v * v / (2 * c.deceleration), 0.315 - 0.01, 1e-3) << "braking from it ends 1 cm short";
  EXPECT_TRUE(std::isinf(safe_speed(scan, 0.2, c))) << "the goal comes before the wall";
  EXPECT_EQ(safe_speed(wall_ahead(0.28), 10, c), 0.0) << "already within the margin";
}

TEST(ObstacleGuard, IgnoresWhatIsBesideThePath) {
  mapping::Scan s;
  s.angle_min = M_PI / 2;  // one point straight to the left, 0.4 m away
  s.angle_increment = 0;
  s.range_min = 0.05;
  s.range_max = 5.6;
  s.ranges = {0.4f};
  EXPECT_TRUE(std::isinf(clearance_ahead(scan_points(s, {}, {0, 0}), centred())));
}

// Level 2, seed 14: the base backed against a plinth stayed "blocked:
// something 0.01 m ahead" for every goal after, on every arc it tried.
TEST(ObstacleGuard, WhatTheFootprintOverlapsBehindItsCentreDoesNotBlockDrivingAway) {
  const auto c = centred();
  const std::vector<Eigen::Vector2d> behind{{-0.2, 0.1}, {-0.25, 0.0}, {-0.2, -0.1}};
  for (const double curvature : {0.0, 0.5, -0.5}) {
    EXPECT_TRUE(std::isinf(clearance_ahead(behind, c, curvature))) << "curvature " << curvature;
  }
  const std::vector<Eigen::Vector2d> in_front{{0.2, 0.1}};
  for (const double curvature : {0.0, 0.5, -0.5})
    EXPECT_EQ(clearance_ahead(in_front, c, curvature), 0.0) << "curvature " << curvature;
}

TEST(ObstacleGuard, PutsTheSweepInTheWorldFrame) {
  mapping::Scan s;
  s.angle_min = 0;  // straight ahead of the lidar, 1 m away
  s.angle_increment = 0;
  s.range_min = 0.05;
  s.range_max = 5.6;
  s.ranges = {1.0f, INFINITY};
  const auto points = scan_points(s, {1.0, 2.0, M_PI / 2}, {0.2, 0});
  ASSERT_EQ(points.size(), 1u) << "a beam without a return is no point";
  EXPECT_NEAR(points[0].x(), 1.0, 1e-9);
  EXPECT_NEAR(points[0].y(), 2.0 + 0.2 + 1.0, 1e-9);
}

TEST(ObstacleGuard, FindsWhereSomethingBlocksThePathAhead) {
  // An L: 2 m east, then 2 m north. A chair leg 0.1 m off the second leg.
  const std::vector<Eigen::Vector2d> path{{0, 0}, {2, 0}, {2, 2}};
  const std::vector<Eigen::Vector2d> leg{{2.1, 1.0}};
  const auto at = path_blocked_at(path, 0.5, 5, leg, 0.3);
  ASSERT_TRUE(at.has_value());
  // The disc touches the leg 0.1 m across, sqrt(0.3^2 - 0.1^2) before it.
  EXPECT_NEAR(at->along, 1.5 + 1.0 - std::sqrt(0.09 - 0.01), 1e-9);
  EXPECT_EQ(at->point, leg[0]);
  EXPECT_FALSE(path_blocked_at(path, 0.5, 2.0, leg, 0.3)) << "beyond the horizon";
  EXPECT_FALSE(path_blocked_at(path, 0.5, 5, {{2.5, 1.0}}, 0.3)) << "beside the path";
  EXPECT_FALSE(path_blocked_at(path, 3.5, 5, leg, 0.3)) << "behind the robot";
  // Of two obstacles the first along the path counts, not the nearest.
  const auto first = path_blocked_at(path, 0, 5, {{2.0, 1.5}, {1.0, 0.2}}, 0.3);
  ASSERT_TRUE(first.has_value());
  EXPECT_NEAR(first->along, 1.0 - std::sqrt(0.09 - 0.04), 1e-9);
}

TEST(ObstacleGuard, LooksAlongTheArcTheRobotIsDriving) {
  const auto c = centred();
  // A post 0.6 m straight ahead: in the way of a straight run...
  const std::vector<Eigen::Vector2d> post{{0.6, 0.0}};
  EXPECT_NEAR(clearance_ahead(post, c), 0.6 - 0.285, 1e-9);
  // ...not of a left turn of 0.35 m radius, which passes it 0.345 m off
  // (the arc's centre is at (0, 0.35): sqrt(0.6^2 + 0.35^2) - 0.35)...
  EXPECT_TRUE(std::isinf(clearance_ahead(post, c, 1 / 0.35)));
  // ...and a post on an arc of 0.5 m radius blocks it where the chord to
  // the post is the footprint's radius plus margin.
  const Eigen::Vector2d on_arc(0.5 * std::sin(1.0), 0.5 * (1 - std::cos(1.0)));
  const double d = clearance_ahead({on_arc}, c, 2.0);
  EXPECT_NEAR(d, 0.5 * 1.0 - 2 * 0.5 * std::asin(0.285 / (2 * 0.5)), 0.011);
}

TEST(ObstacleGuard, SeesASweepFromWhereTheBaseIsNow) {
  // A point 1 m ahead when the sweep was taken; the base has since driven
  // 0.1 m on and turned left by 90 degrees.
  const auto now = in_base_frame({{1.0, 0.0}}, {0.1, 0.0, M_PI / 2});
  EXPECT_NEAR(now[0].x(), 0.0, 1e-9);
  EXPECT_NEAR(now[0].y(), -0.9, 1e-9) << "on its right";
}

// Level 3, seed 20: the base drove up to a chair leg that the scanner,
// blind within 0.2 m of itself, had stopped seeing 0.14 m before contact.
TEST(SweepMemory, KeepsWhatTheScannerCanNoLongerSeeUntilItCouldSeeItAgain) {
  const Eigen::Vector2d lidar(0.202, 0);
  const Eigen::Vector2d leg(0.7, 0.1);  // world; the base starts at the origin facing +x
  // A sweep of one beam per 0.01 rad that sees the leg where it is, if
  // it is far enough from the scanner.
  const auto sweep = [&](const Pose2& base) {
    mapping::Scan s;
    s.angle_min = -2.0;
    s.angle_increment = 0.01;
    s.range_min = 0.2;
    s.range_max = 5.6;
    s.ranges.assign(401, INFINITY);
    const Eigen::Vector2d d = leg - scanner_at(base, lidar);
    const int i = static_cast<int>(std::lround((std::atan2(d.y(), d.x()) - base.yaw - s.angle_min) / 0.01));
    const double r = d.norm();
    if (r >= s.range_min) s.ranges[static_cast<std::size_t>(i)] = static_cast<float>(r);
    return s;
  };
  SweepMemory memory(lidar);
  const GuardConfig c;
  EXPECT_EQ(memory.update(sweep({0, 0, 0}), {0, 0, 0}).size(), 1u);
  EXPECT_TRUE(memory.remembered({0, 0, 0}).empty());
  memory.moved(0.35, 0, 1.0);
  const Pose2 near{0.35, 0, 0};  // the leg 0.16 m from the scanner
  EXPECT_TRUE(memory.update(sweep(near), near).empty()) << "the sweep no longer sees it";
  const auto kept = memory.remembered(near);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_NEAR((kept[0] - leg).norm(), 0.0, 0.01) << "as the beam saw it";
  EXPECT_LT(clearance_ahead(in_base_frame(kept, near), c), 0.1) << "the guard stops for it";
  // The pose estimate jumps 2 cm to the left (the gps) while the wheels
  // stand still: the leg stays where it was seen from the base.
  const auto jumped = memory.remembered({0.35, 0.02, 0});
  ASSERT_EQ(jumped.size(), 1u);
  EXPECT_NEAR((jumped[0] - kept[0] - Eigen::Vector2d(0, 0.02)).norm(), 0.0, 1e-9);
  memory.update(sweep(near), near);
  EXPECT_EQ(memory.remembered(near).size(), 1u) << "kept while it stays in the blind patch";
  // Backed off, the scanner could see it again: the sweeps are the truth.
  memory.moved(-0.15, 0, 1.0);
  const Pose2 back{0.2, 0, 0};
  EXPECT_EQ(memory.update(sweep(back), back).size(), 1u);
  EXPECT_TRUE(memory.remembered(back).empty());
  mapping::Scan empty = sweep(back);
  empty.ranges.assign(empty.ranges.size(), INFINITY);
  EXPECT_TRUE(memory.update(empty, back).empty());
  EXPECT_TRUE(memory.remembered(back).empty()) << "gone, once a sweep that could see it does not";
}

}  // namespace
}  // namespace tiago::navigation
