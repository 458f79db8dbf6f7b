#include "services/navigation/obstacle_guard.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tiago::navigation {
namespace {

/// A sweep from a lidar at the base's centre that sees one wall across its
/// path, `d` m ahead of the lidar.
mapping::Scan wall_ahead(double d) {
  mapping::Scan s;
  s.angle_min = -2.0;
  s.angle_increment = 4.0 / 400;
  s.range_min = 0.05;
  s.range_max = 5.6;
  for (int i = 0; i <= 400; ++i) {
    const double a = s.angle_min + i * s.angle_increment;
    s.ranges.push_back(std::cos(a) > 1e-6 ? static_cast<float>(d / std::cos(a)) : INFINITY);
  }
  return s;
}

GuardConfig centred() {
  GuardConfig c;
  c.lidar_in_base = {0, 0};
  return c;
}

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
  EXPECT_TRUE(std::isinf(clearance_ahead(s, centred())));
}

}  // namespace
}  // namespace tiago::navigation
