#include "services/planning/path_shortening.hpp"

#include "services/planning/astar.hpp"

#include <gtest/gtest.h>

namespace tiago::planning {
namespace {

grid::OccupancyGrid room_with_pillar() {
  // 4 x 3 m at 5 cm, a 1 m pillar in the middle.
  grid::OccupancyGrid g(grid::covering({0, 0}, {4, 3}, 0.05), 0);
  for (int y = 0; y < g.info.height; ++y)
    for (int x = 0; x < g.info.width; ++x) {
      const auto p = g.info.centre({x, y});
      if (std::abs(p.x() - 2) < 0.5 && std::abs(p.y() - 1.5) < 0.5) g[{x, y}] = 100;
    }
  return g;
}

TEST(SegmentFree, SeesAcrossFreeSpaceAndNotThroughAnObstacle) {
  const auto g = room_with_pillar();
  const Traversability t;
  EXPECT_TRUE(t.segment_free(g, {0.2, 0.2}, {3.8, 0.2}));
  EXPECT_FALSE(t.segment_free(g, {0.2, 1.5}, {3.8, 1.5}));
  EXPECT_FALSE(t.segment_free(g, {0.2, 0.2}, {3.8, 2.8})) << "the diagonal crosses the pillar";
  EXPECT_FALSE(t.segment_free(g, {0.2, 0.2}, {5.0, 0.2})) << "leaving the map is not free";
}

TEST(SegmentFree, DoesNotSlipBetweenTwoCellsThatMeetAtACorner) {
  grid::GridInfo info;
  info.resolution = 1;
  info.width = info.height = 2;
  grid::OccupancyGrid g(info, 0);
  g[{1, 0}] = 100;
  g[{0, 1}] = 100;
  EXPECT_FALSE(Traversability{}.segment_free(g, {0.5, 0.5}, {1.5, 1.5}));
}

TEST(SegmentFree, HonoursACostCeiling) {
  grid::OccupancyGrid g(grid::covering({0, 0}, {1, 1}, 0.1), 0);
  g[{5, 5}] = 50;
  const Traversability t;
  EXPECT_TRUE(t.segment_free(g, {0.05, 0.55}, {0.95, 0.55}));
  EXPECT_FALSE(t.segment_free(g, {0.05, 0.55}, {0.95, 0.55}, 40));
}

TEST(PathShortening, LeavesAroundAPillarOnlyTheCornersAndKeepsEverySegmentFree) {
  const auto g = room_with_pillar();
  AStarConfig c;
  c.cost_weight = 0;
  AStar a(c);
  const Eigen::Vector2d s(0.3, 1.52), t(3.7, 1.48);
  const auto p = a.search(g, g.info.cell_of(s), g.info.cell_of(t));
  ASSERT_TRUE(p);
  auto w = shorten(g, c.traversability, p->cells, s, t);
  EXPECT_EQ(w.front(), s);
  EXPECT_EQ(w.back(), t);
  EXPECT_LE(w.size(), 5u);
  for (std::size_t i = 1; i < w.size(); ++i) EXPECT_TRUE(c.traversability.segment_free(g, w[i - 1], w[i]));
  const double greedy = length(w);
  EXPECT_LT(greedy, p->cost + 1e-9) << "shorter than the grid path";
  pull_taut(g, c.traversability, w);
  for (std::size_t i = 1; i < w.size(); ++i) EXPECT_TRUE(c.traversability.segment_free(g, w[i - 1], w[i]));
  EXPECT_LE(length(w), greedy + 1e-12);
  // The taut string around the pillar's half-perimeter: over two corners.
  const double best = (Eigen::Vector2d(1.5, 2.0) - s).norm() + 1.0 + (t - Eigen::Vector2d(2.5, 2.0)).norm();
  EXPECT_LT(length(w), best * 1.02);
}

TEST(PathShortening, AStraightFreeLineBecomesOneSegment) {
  grid::OccupancyGrid g(grid::covering({0, 0}, {2, 2}, 0.05), 0);
  AStar a;
  const Eigen::Vector2d s(0.1, 0.1), t(1.9, 1.3);
  const auto p = a.search(g, g.info.cell_of(s), g.info.cell_of(t));
  ASSERT_TRUE(p);
  const auto w = shorten(g, a.config().traversability, p->cells, s, t);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_NEAR(length(w), (t - s).norm(), 1e-12);
}

}  // namespace
}  // namespace tiago::planning
