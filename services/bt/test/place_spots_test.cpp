#include "services/bt/place_spots.hpp"

#include <gtest/gtest.h>

namespace tiago::bt {
namespace {

places::Surface table() {
  places::Surface s;
  s.name = "table";
  s.role = "placement";
  s.min = {0, 0};
  s.max = {1.0, 0.6};
  s.height = 0.74;
  return s;
}

TEST(PlaceSpots, SpotsAreInsideTheEdgesNearestTheRobotFirstAndApart) {
  const auto spots = free_spots(table(), {}, {-1.0, 0.3});
  ASSERT_GE(spots.size(), 6u);
  EXPECT_LE(spots.size(), static_cast<std::size_t>(SpotConfig{}.max_spots));
  for (const auto& p : spots) EXPECT_TRUE(table().contains(p, 0.1 - 1e-9)) << p.transpose();
  EXPECT_NEAR(spots[0].x(), 0.1, 1e-9);  // the edge facing the robot
  EXPECT_NEAR(spots[0].y(), 0.3, 1e-9);
  for (std::size_t i = 0; i < spots.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_GE((spots[i] - spots[j]).norm(), SpotConfig{}.spread - 1e-9);
}

TEST(PlaceSpots, ObstaclesKeepSpotsAwayAndAFullTableHasNone) {
  const std::vector<SurfaceObstacle> box{{{0.1, 0.3}, 0.12}};
  for (const auto& p : free_spots(table(), box, {-1.0, 0.3}))
    EXPECT_GE((p - Eigen::Vector2d(0.1, 0.3)).norm(), 0.12 + 0.045 + 0.06 - 1e-9);
  std::vector<SurfaceObstacle> full;
  for (double x = 0.1; x < 1.0; x += 0.1)
    for (double y = 0.1; y < 0.6; y += 0.1) full.push_back({{x, y}, 0.05});
  EXPECT_TRUE(free_spots(table(), full, {-1.0, 0.3}).empty());
}

}  // namespace
}  // namespace tiago::bt
