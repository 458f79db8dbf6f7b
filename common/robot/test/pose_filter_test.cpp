#include "common/robot/pose_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace tiago::robot {
namespace {

double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

/// A differential-drive base driven by wheel speeds: the truth, and the
/// odometry its encoders count with each wheel's radius off by a fraction.
struct Drive {
  Base base;
  PlanarPose truth, odometry;
  double left_error{0}, right_error{0};

  static void roll(PlanarPose& p, double left, double right, double separation) {
    const double along = (left + right) / 2, turn = (right - left) / separation;
    p.x += along * std::cos(p.yaw + turn / 2);
    p.y += along * std::sin(p.yaw + turn / 2);
    p.yaw = wrap(p.yaw + turn);
  }
  /// One 10 ms step at wheel rim speeds `left`, `right` (m/s).
  void step(double left, double right) {
    const double dl = left * 0.01, dr = right * 0.01;
    roll(truth, dl, dr, base.wheel_separation);
    roll(odometry, dl * (1 + left_error), dr * (1 + right_error), base.wheel_separation);
  }
};

Localisation tiago_noise() {
  Localisation n;
  n.gps_sigma = 0.01;
  n.compass_sigma = 0.005;
  n.odometry_sigma = 0.01;
  return n;
}

TEST(PoseFilter, AStillRobotAveragesItsReadings) {
  const Localisation noise = tiago_noise();
  PoseFilter filter(Base{}, noise);
  EXPECT_FALSE(filter.estimate());
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0, 1);
  const PlanarPose truth{1.5, -0.4, 3.1};  // near +-pi: the heading wraps
  for (int i = 0; i < 400; ++i)
    filter.step({}, truth.x + noise.gps_sigma * unit(rng), truth.y + noise.gps_sigma * unit(rng),
                wrap(truth.yaw + noise.compass_sigma * unit(rng)));
  const auto e = filter.estimate();
  ASSERT_TRUE(e);
  // 400 samples: a twentieth of a sample's sigma; 3 of those is 1.5 mm and 0.75 mrad.
  EXPECT_LT(std::hypot(e->x - truth.x, e->y - truth.y), 0.0015);
  EXPECT_LT(std::abs(wrap(e->yaw - truth.yaw)), 0.00075);
  EXPECT_NEAR(std::sqrt(filter.covariance()(0, 0)), noise.gps_sigma / 20, 1e-4) << "it knows how sure it is";
}

TEST(PoseFilter, ExactReadingsStayExact) {
  PoseFilter filter(Base{}, tiago_noise());
  Drive d;
  d.truth = {0.3, 0.2, 0.5};
  for (int i = 0; i < 1000; ++i) {
    d.step(0.4, 0.5);
    filter.step(d.odometry, d.truth.x, d.truth.y, d.truth.yaw);
  }
  const auto e = filter.estimate();
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->x, d.truth.x, 1e-9);
  EXPECT_NEAR(e->y, d.truth.y, 1e-9);
  EXPECT_NEAR(wrap(e->yaw - d.truth.yaw), 0, 1e-9);
}

TEST(PoseFilter, ADrivingRobotFollowsTheTruthNotTheOdometrysDrift) {
  const Localisation noise = tiago_noise();
  PoseFilter filter(Base{}, noise);
  Drive d;
  d.truth = {0.5, 0.5, 0};
  d.odometry = {};  // the odom frame's origin is where the run began
  d.left_error = 0.02, d.right_error = -0.02;  // twice the sigma, in opposite senses: it turns off its arc
  std::mt19937 rng(11);
  std::normal_distribution<double> unit(0, 1);
  double raw_sq = 0, filtered_sq = 0, worst = 0, heading_sq = 0;
  int n = 0;
  // 40 s: straight, a turn on the spot, an arc, a stop; half a metre a second at most.
  for (int i = 0; i < 4000; ++i) {
    const int phase = i / 1000;
    const double left = phase == 0 ? 0.5 : phase == 1 ? -0.2 : phase == 2 ? 0.3 : 0.0;
    const double right = phase == 0 ? 0.5 : phase == 1 ? 0.2 : phase == 2 ? 0.45 : 0.0;
    d.step(left, right);
    const double gx = d.truth.x + noise.gps_sigma * unit(rng), gy = d.truth.y + noise.gps_sigma * unit(rng);
    const PlanarPose& e = filter.step(d.odometry, gx, gy, wrap(d.truth.yaw + noise.compass_sigma * unit(rng)));
    if (i < 200) continue;  // the first two seconds settle it
    const double err = std::hypot(e.x - d.truth.x, e.y - d.truth.y);
    raw_sq += std::pow(gx - d.truth.x, 2) + std::pow(gy - d.truth.y, 2);
    filtered_sq += err * err;
    worst = std::max(worst, err);
    heading_sq += std::pow(wrap(e.yaw - d.truth.yaw), 2);
    ++n;
  }
  const double raw = std::sqrt(raw_sq / n), filtered = std::sqrt(filtered_sq / n);
  EXPECT_NEAR(raw, noise.gps_sigma * std::sqrt(2.0), 0.001) << "the gps alone";
  EXPECT_LT(filtered, raw / 5) << "raw " << raw << " m, filtered " << filtered << " m";
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(std::sqrt(heading_sq / n), noise.compass_sigma / 2) << "rad";
  // The odometry alone, started at the truth, would be metres off by now.
  EXPECT_GT(std::hypot(d.odometry.x + 0.5 - d.truth.x, d.odometry.y + 0.5 - d.truth.y), 0.3);
}

}  // namespace
}  // namespace tiago::robot
