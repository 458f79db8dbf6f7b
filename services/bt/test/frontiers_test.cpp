#include "services/bt/frontiers.hpp"

#include <gtest/gtest.h>

namespace tiago::bt {
namespace {

/// A 4 m x 2 m room of 0.05 m cells, walls round it, and the east half not seen yet.
grid::OccupancyGrid half_seen_room() {
  grid::OccupancyGrid g(grid::covering({0, 0}, {4, 2}, 0.05), grid::kFree);
  for (int y = 0; y < g.info.height; ++y)
    for (int x = 0; x < g.info.width; ++x) {
      const bool wall = x < 2 || y < 2 || x >= g.info.width - 2 || y >= g.info.height - 2;
      g[{x, y}] = wall ? grid::kOccupied : (x >= g.info.width / 2 ? grid::kUnknown : grid::kFree);
    }
  return g;
}

TEST(Frontiers, TheEdgeOfTheUnseenHalfIsTheFrontier) {
  const auto g = half_seen_room();
  const auto fs = find_frontiers(g, {0.5, 1.0});
  ASSERT_EQ(fs.size(), 1u);
  EXPECT_NEAR(fs[0].goal.x(), 1.975, 1e-9);  // the last free column
  EXPECT_NEAR(fs[0].goal.y(), 1.0, 0.05);
  EXPECT_NEAR(fs[0].length, 1.8, 1e-9);       // 36 cells between the walls
  EXPECT_NEAR(fs[0].path, 1.475, 0.05);
  EXPECT_GT(fs[0].gain, 1.0);
}

TEST(Frontiers, AFullyKnownRoomHasNone) {
  auto g = half_seen_room();
  for (auto& v : g.data)
    if (v == grid::kUnknown) v = grid::kFree;
  EXPECT_TRUE(find_frontiers(g, {0.5, 1.0}).empty());
}

TEST(Frontiers, AFrontierBehindAWallIsNotReachable) {
  auto g = half_seen_room();
  // A wall across the room, west of the unseen half.
  for (int y = 0; y < g.info.height; ++y) g[{30, y}] = grid::kOccupied;
  EXPECT_TRUE(find_frontiers(g, {0.5, 1.0}).empty());
  // From the east side of that wall the frontier is there.
  EXPECT_EQ(find_frontiers(g, {1.7, 1.0}).size(), 1u);
}

TEST(Frontiers, ShortFrontiersAreLeftOutAndCloserBetterOnesComeFirst) {
  auto g = half_seen_room();
  for (auto& v : g.data)
    if (v == grid::kUnknown) v = grid::kFree;
  g[{10, 20}] = grid::kUnknown;  // a missed cell: a frontier of 4 cells, 0.2 m
  EXPECT_TRUE(find_frontiers(g, {0.5, 1.0}).empty());
  FrontierConfig keep_all;
  keep_all.min_length = 0;
  EXPECT_EQ(find_frontiers(g, {0.5, 1.0}, keep_all).size(), 1u);
  // Two unseen pockets of the same size: the nearer one first.
  for (int y = 5; y < 15; ++y)
    for (int x = 5; x < 15; ++x) g[{x, y}] = grid::kUnknown;
  for (int y = 5; y < 15; ++y)
    for (int x = 60; x < 70; ++x) g[{x, y}] = grid::kUnknown;
  g[{10, 20}] = grid::kFree;
  const auto fs = find_frontiers(g, {3.5, 1.0});
  ASSERT_EQ(fs.size(), 2u);
  EXPECT_GT(fs[0].goal.x(), 2.0);
  EXPECT_LT(fs[0].path, fs[1].path);
}

TEST(Frontiers, WalkDistancesGoRoundWalls) {
  auto g = half_seen_room();
  for (auto& v : g.data)
    if (v == grid::kUnknown) v = grid::kFree;
  for (int y = 0; y < 30; ++y) g[{40, y}] = grid::kOccupied;  // a wall from the south, a gap in the north
  const auto d = walk_distances(g, {1.0, 0.5}, 100, 0.5);
  const float straight = 2.0F;
  const float round = d[g.info.cell_of({3.0, 0.5})];
  EXPECT_GT(round, straight + 0.8F);  // up to the gap at y = 1.5 and down again
  EXPECT_LT(round, straight + 2.2F);
  EXPECT_TRUE(std::isinf(d[{0, 0}]));   // in the wall
}

}  // namespace
}  // namespace tiago::bt
