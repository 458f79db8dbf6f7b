#include "services/mapping/cspace.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

namespace tiago::mapping {
namespace {

grid::OccupancyGrid free_room(double size = 3.0, double res = 0.025) {
  return grid::OccupancyGrid(grid::covering({0, 0}, {size, size}, res), grid::kFree);
}

TEST(Cspace, CellsWithinTheRobotRadiusPlusMarginOfAnObstacleAreForbidden) {
  auto map = free_room();
  const grid::Cell post = map.info.cell_of({1.5, 1.5});
  map[post] = grid::kOccupied;
  InflationConfig c;  // 0.265 + 0.05 m
  const auto cs = inflate(map, c);
  auto at = [&](double dx) { return cs[map.info.cell_of({1.5 + 0.0125 + dx, 1.5 + 0.0125})]; };
  EXPECT_EQ(at(0), 100);
  EXPECT_EQ(at(0.30), 100) << "0.3 m from the post's centre, 0.2875 m from its face";
  EXPECT_LT(at(0.35), 100);
  EXPECT_GT(at(0.35), 0);
  EXPECT_EQ(at(0.7), 0) << "beyond the cost radius";
}

TEST(Cspace, AGapTheFootprintClearsByLessThanItsMarginIsPassOnly) {
  // Two walls 0.65 m apart: the footprint (0.53 m) clears each by 6 cm at
  // the middle, more than the pass margin (3 cm), less than the margin (8 cm).
  auto map = free_room();
  for (int x = 0; x < map.info.width; ++x) {
    map[{x, 40}] = grid::kOccupied;  // y 1.0 to 1.025
    map[{x, 67}] = grid::kOccupied;  // y 1.675 to 1.7: 0.65 m of floor between them
  }
  InflationConfig c;
  c.margin = 0.08;
  c.pass_margin = 0.03;
  const auto cs = inflate(map, c);
  std::vector<int> row;
  for (int y = 41; y < 67; ++y) row.push_back(cs[{60, y}]);
  EXPECT_EQ(*std::min_element(row.begin(), row.end()), grid::kPassOnly) << "the middle: the robot passes";
  EXPECT_EQ(cs[grid::Cell({60, 41 + 10})], grid::kOccupied) << "0.2625 m from a wall's face";
  // Beyond the margin, the costs stay below the band.
  c.pass_margin = c.margin;
  const auto without = inflate(map, c);
  for (int y = 41; y < 67; ++y) EXPECT_EQ(without[grid::Cell({60, y})], grid::kOccupied) << y;
  const auto open = inflate(free_room(), c);
  auto one_post = free_room();
  one_post[grid::Cell({60, 60})] = grid::kOccupied;
  const auto post = inflate(one_post, c);
  int highest = 0;
  for (const auto v : post.data)
    if (v < grid::kOccupied) highest = std::max<int>(highest, v);
  EXPECT_EQ(highest, grid::kHighestCost) << "the edge of the margin";
  EXPECT_EQ(open[grid::Cell({60, 60})], 0);
}

TEST(Cspace, CostFallsOffWithDistanceFromTheObstacle) {
  auto map = free_room();
  for (int y = 0; y < map.info.height; ++y) map[{0, y}] = grid::kOccupied;  // a wall along x = 0
  const auto cs = inflate(map, InflationConfig{});
  std::int8_t previous = 100;
  for (int x = 1; x < 40; ++x) {
    const auto v = cs[{x, 60}];
    EXPECT_LE(v, previous) << "x cell " << x;
    previous = v;
  }
  EXPECT_EQ(previous, 0);
}

TEST(Cspace, UnknownCellsBlockUnlessConfiguredOtherwise) {
  auto map = free_room();
  for (int x = 0; x < map.info.width; ++x) map[{x, 0}] = grid::kUnknown;
  InflationConfig c;
  EXPECT_EQ(inflate(map, c)[grid::Cell({50, 5})], 100);
  c.unknown_is_obstacle = false;
  const auto cs = inflate(map, c);
  EXPECT_EQ(cs[grid::Cell({50, 0})], grid::kUnknown);
  EXPECT_EQ(cs[grid::Cell({50, 5})], 0);
}

TEST(Cspace, ASurfaceTheLidarSeesNothingOfIsSolidAndKeepsTheRobotOff) {
  // A table top from (1, 1) to (2, 1.5) whose legs the lidar has not seen.
  const auto map = free_room();
  const auto solid = with_solids(map, {{{1.0, 1.0}, {2.0, 1.5}}});
  EXPECT_EQ(solid[map.info.cell_of({1.5, 1.25})], grid::kOccupied);
  EXPECT_EQ(solid[map.info.cell_of({1.01, 1.01})], grid::kOccupied);
  EXPECT_EQ(solid[map.info.cell_of({0.98, 1.25})], grid::kFree) << "outside its edge";
  EXPECT_EQ(map[map.info.cell_of({1.5, 1.25})], grid::kFree) << "the map itself is left as it was";
  const auto cs = inflate(solid, InflationConfig{});
  EXPECT_EQ(cs[map.info.cell_of({0.8, 1.25})], 100) << "0.2 m from the edge: the footprint would be under the top";
  EXPECT_LT(cs[map.info.cell_of({0.6, 1.25})], 100);
  // A solid off the grid changes nothing and does not throw.
  EXPECT_EQ(with_solids(map, {{{5, 5}, {6, 6}}}).data, map.data);
}

// A chair's seat at 0.45 m over legs the lidar's plane sees as four dots:
// from the height map, the seat is an obstacle; the floor, a surface's
// edge seen a cell out and unseen cells are not.
TEST(Cspace, WhatTheCameraSawStandingOnTheFloorIsSolid) {
  const auto map = free_room();
  // The height map: 5 cm cells over the room, offset from the map's grid.
  grid::GridInfo seen = grid::covering({-0.1, -0.1}, {3.1, 3.1}, 0.05);
  std::vector<std::int8_t> cm(seen.size(), -1);
  const auto set = [&](Eigen::Vector2d lo, Eigen::Vector2d hi, std::int8_t h) {
    for (int i = 0; i < static_cast<int>(seen.size()); ++i) {
      const auto c = seen.centre(seen.cell(i));
      if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) cm[static_cast<std::size_t>(i)] = h;
    }
  };
  set({0, 0}, {3, 3}, 0);                 // floor seen everywhere
  set({1.0, 1.0}, {1.4, 1.4}, 45);        // the seat
  set({2.0, 2.0}, {2.2, 2.2}, 3);         // a rug, 3 cm
  set({0.5, 2.56}, {1.5, 2.59}, 90);      // a worktop's edge seen a cell (5 cm) out of the solid
  set({2.5, 0.5}, {2.7, 0.7}, -1);        // never seen
  const std::vector<Solid> solids{{{0.5, 2.6}, {1.5, 3.0}}};
  const auto layer = with_seen(map, seen, cm, solids, SeenLayerConfig{});
  EXPECT_EQ(layer[map.info.cell_of({1.2, 1.2})], grid::kOccupied) << "the seat";
  EXPECT_EQ(layer[map.info.cell_of({1.02, 1.38})], grid::kOccupied) << "its corner";
  EXPECT_EQ(layer[map.info.cell_of({0.9, 1.2})], grid::kFree) << "beside it";
  EXPECT_EQ(layer[map.info.cell_of({2.1, 2.1})], grid::kFree) << "the rug is floor";
  EXPECT_EQ(layer[map.info.cell_of({1.0, 2.56})], grid::kFree) << "the worktop's edge is the worktop";
  EXPECT_EQ(layer[map.info.cell_of({2.6, 0.6})], grid::kFree) << "unseen adds nothing";

  // The robot keeps its footprint off the seat, which the lidar misses.
  const auto cs = inflate(layer, InflationConfig{});
  EXPECT_EQ(cs[map.info.cell_of({1.2 - 0.3, 1.2})], 100);
  EXPECT_EQ(inflate(map, InflationConfig{})[map.info.cell_of({1.2, 1.2})], 0) << "without the layer: free";

  SeenLayerConfig off;
  off.enabled = false;
  EXPECT_EQ(with_seen(map, seen, cm, solids, off).data, map.data);
  cm.pop_back();
  EXPECT_THROW(with_seen(map, seen, cm, solids, SeenLayerConfig{}), std::invalid_argument);
}

TEST(Cspace, ObstacleDistanceIsEuclidean) {
  auto map = free_room(1.0, 0.1);
  map[{0, 0}] = grid::kOccupied;
  const auto d = obstacle_distance(map, InflationConfig{});
  EXPECT_NEAR((d[{3, 4}]), 0.5, 1e-4);
  EXPECT_FLOAT_EQ((d[{0, 0}]), 0.0f);
}

}  // namespace
}  // namespace tiago::mapping
