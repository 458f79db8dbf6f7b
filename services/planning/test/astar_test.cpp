#include "services/planning/astar.hpp"

#include <gtest/gtest.h>

#include <queue>
#include <random>
#include <string>

namespace tiago::planning {
namespace {

/// A grid from rows of text, top row first: '#' blocked, '.' free, digits
/// a cost of 10 * digit, '?' unknown. Resolution 1 m.
grid::OccupancyGrid parse(const std::vector<std::string>& rows) {
  grid::GridInfo info;
  info.resolution = 1.0;
  info.width = static_cast<int>(rows[0].size());
  info.height = static_cast<int>(rows.size());
  grid::OccupancyGrid g(info, 0);
  for (int r = 0; r < info.height; ++r)
    for (int x = 0; x < info.width; ++x) {
      const char ch = rows[static_cast<std::size_t>(r)][static_cast<std::size_t>(x)];
      g[{x, info.height - 1 - r}] = ch == '#' ? 100 : ch == '?' ? -1 : ch == '.' ? 0 : static_cast<std::int8_t>(10 * (ch - '0'));
    }
  return g;
}

/// Dijkstra over the same moves and costs: the reference optimum.
double dijkstra(const grid::OccupancyGrid& g, grid::Cell s, grid::Cell t, double weight) {
  const Traversability trav;
  std::vector<double> d(g.info.size(), INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  d[static_cast<std::size_t>(g.info.index(s))] = 0;
  q.push({0, g.info.index(s)});
  while (!q.empty()) {
    auto [du, u] = q.top();
    q.pop();
    if (du > d[static_cast<std::size_t>(u)]) continue;
    const grid::Cell c = g.info.cell(u);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        if (!dx && !dy) continue;
        const grid::Cell n{c.x + dx, c.y + dy};
        if (!trav.free(g, n)) continue;
        if (dx && dy && (!trav.free(g, grid::Cell{c.x + dx, c.y}) || !trav.free(g, grid::Cell{c.x, c.y + dy}))) continue;
        const double w = (dx && dy ? M_SQRT2 : 1.0) * (1 + weight / 99.0 * std::max<int>(0, g[n]));
        auto& dn = d[static_cast<std::size_t>(g.info.index(n))];
        if (du + w < dn) {
          dn = du + w;
          q.push({dn, g.info.index(n)});
        }
      }
  }
  return d[static_cast<std::size_t>(g.info.index(t))];
}

TEST(AStar, FindsTheDiagonalOnAnEmptyGrid) {
  const auto g = parse(std::vector<std::string>(10, std::string(10, '.')));
  AStar a;
  const auto p = a.search(g, {0, 0}, {9, 9});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->cost, 9 * M_SQRT2, 1e-9);
  EXPECT_EQ(p->cells.size(), 10u);
  EXPECT_EQ(p->expanded, 10u) << "a consistent heuristic with deep tie-breaking walks straight in";
}

TEST(AStar, GoesThroughTheOnlyGapInAWall) {
  const auto g = parse({
      ".......",
      ".......",
      "######.",
      ".......",
      ".......",
  });
  AStar a;
  const auto p = a.search(g, {0, 0}, {0, 4});
  ASSERT_TRUE(p);
  // Up and right to the gap at (6, 2), through it, and back: known optimum.
  EXPECT_NEAR(p->cost, dijkstra(g, {0, 0}, {0, 4}, 2.0), 1e-9);
  EXPECT_NEAR(p->cost, 2 * (5 + M_SQRT2) + 2, 1e-9);
  bool through_gap = false;
  for (auto c : p->cells) through_gap = through_gap || (c == grid::Cell{6, 2});
  EXPECT_TRUE(through_gap);
}

TEST(AStar, ReportsNoPathWhenTheGoalIsWalledOff) {
  const auto g = parse({
      "..#..",
      "..#..",
      "..#..",
  });
  AStar a;
  EXPECT_FALSE(a.search(g, {0, 0}, {4, 2}));
}

TEST(AStar, RefusesAStartOrGoalInAnObstacle) {
  const auto g = parse({
      "#....",
      "....#",
  });
  AStar a;
  EXPECT_FALSE(a.search(g, {0, 1}, {3, 0}));
  EXPECT_FALSE(a.search(g, {0, 0}, {4, 0}));
}

TEST(AStar, NeverCutsTheCornerOfAnObstacle) {
  // The only diagonal way from (0,0) to (1,1) squeezes between two blocks.
  const auto g = parse({
      "#.",
      ".#",
  });
  AStar a;
  EXPECT_FALSE(a.search(g, {0, 0}, {1, 1}));
  const auto g2 = parse({
      "...",
      ".#.",
      "...",
  });
  const auto p = a.search(g2, {0, 0}, {2, 2});
  ASSERT_TRUE(p);
  for (std::size_t i = 1; i < p->cells.size(); ++i) {
    const auto a0 = p->cells[i - 1], a1 = p->cells[i];
    if (a0.x != a1.x && a0.y != a1.y) {
      EXPECT_NE(g2[grid::Cell({a1.x, a0.y})], 100);
      EXPECT_NE(g2[grid::Cell({a0.x, a1.y})], 100);
    }
  }
  EXPECT_NEAR(p->cost, 4.0, 1e-9) << "round the block by its sides";
}

TEST(AStar, UnknownCellsBlockByDefault) {
  const auto g = parse({"..?.."});
  AStar a;
  EXPECT_FALSE(a.search(g, {0, 0}, {4, 0}));
  AStarConfig c;
  c.traversability.unknown_blocks = false;
  AStar b(c);
  EXPECT_TRUE(b.search(g, {0, 0}, {4, 0}));
}

TEST(AStar, TheCostGradientPushesThePathAwayFromWalls) {
  // A corridor whose lower lane is dear: the path takes the upper one.
  const auto g = parse({
      "..........",
      "..........",
      "9999999999",
  });
  AStar a;
  const auto p = a.search(g, {0, 1}, {9, 1});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->cost, dijkstra(g, {0, 1}, {9, 1}, 2.0), 1e-9);
  AStarConfig flat;
  flat.cost_weight = 0;
  const auto q = AStar(flat).search(g, {0, 0}, {9, 0});
  ASSERT_TRUE(q);
  EXPECT_NEAR(q->cost, 9.0, 1e-9) << "without weight the dear lane is as good as any";
}

TEST(AStar, MatchesDijkstraOnRandomGrids) {
  std::mt19937 rng(42);
  AStar a;  // one search object reused: stale state must not leak between queries
  int solved = 0;
  for (int trial = 0; trial < 200; ++trial) {
    grid::GridInfo info;
    info.resolution = 1.0;
    info.width = 30;
    info.height = 20;
    grid::OccupancyGrid g(info, 0);
    std::uniform_int_distribution<int> value(0, 9);
    for (auto& v : g.data) {
      const int r = value(rng);
      v = r < 3 ? 100 : static_cast<std::int8_t>(r == 9 ? 90 : r * 5);
    }
    const grid::Cell s{0, 0}, t{29, 19};
    g[s] = 0;
    g[t] = 0;
    const double ref = dijkstra(g, s, t, 2.0);
    const auto p = a.search(g, s, t);
    ASSERT_EQ(p.has_value(), std::isfinite(ref)) << "trial " << trial;
    if (p) {
      ++solved;
      EXPECT_NEAR(p->cost, ref, 1e-6) << "trial " << trial;
    }
  }
  EXPECT_GT(solved, 20);
}

TEST(AStar, OctileDistanceIsTheEmptyGridOptimum) {
  EXPECT_DOUBLE_EQ(octile({0, 0}, {3, 0}), 3.0);
  EXPECT_DOUBLE_EQ(octile({0, 0}, {3, 3}), 3 * M_SQRT2);
  EXPECT_DOUBLE_EQ(octile({1, 1}, {-2, 5}), 4 + 3 * (M_SQRT2 - 1));
}

}  // namespace
}  // namespace tiago::planning
