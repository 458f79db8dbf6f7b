#include "services/planning/planner.hpp"

#include "services/mapping/cspace.hpp"
#include "services/planning/ompl_planner.hpp"
#include "tests/eval/world_raster.hpp"

#include <gtest/gtest.h>

#include <random>

namespace tiago::planning {
namespace {

grid::OccupancyGrid corridor() {
  // 3 x 1 m, walls along the long sides, inflated by hand: the middle row free.
  grid::OccupancyGrid g(grid::covering({0, 0}, {3, 1}, 0.1), 0);
  for (int x = 0; x < g.info.width; ++x)
    for (int y : {0, 1, 2, 7, 8, 9}) g[{x, y}] = 100;
  return g;
}

TEST(Planner, AnOccupiedStartPlansFromTheNearestFreeCellAndStillBeginsAtTheStart) {
  Planner p;
  const auto out = p.plan(corridor(), {{0.5, 0.15}, {2.5, 0.5}});
  ASSERT_EQ(out.error, PlanError::kOk) << out.message;
  EXPECT_EQ(out.path.front(), Eigen::Vector2d(0.5, 0.15));
  EXPECT_NEAR(out.path[1].y(), 0.35, 1e-9) << "the first free row";
  EXPECT_EQ(out.path.back(), Eigen::Vector2d(2.5, 0.5));
}

TEST(Planner, AnOccupiedGoalMovesToTheNearestFreeCellWithinTheTolerance) {
  Planner p;
  PlanRequest r{{0.5, 0.5}, {2.5, 0.85}};
  auto out = p.plan(corridor(), r);
  ASSERT_EQ(out.error, PlanError::kOk) << out.message;
  EXPECT_NEAR(out.goal.y(), 0.65, 1e-9);
  EXPECT_EQ(out.path.back(), out.goal);
  r.goal_tolerance = 0.1;
  out = p.plan(corridor(), r);
  EXPECT_EQ(out.error, PlanError::kGoalOccupied);
  EXPECT_NE(out.message.find("0.1 m"), std::string::npos) << out.message;
}

TEST(Planner, CrossesAPassOnlyGapWhenThereIsNoOtherWayButEndsOutsideIt) {
  // Two rooms joined by a pass-only cell in the wall between them (x 1.5).
  grid::OccupancyGrid g(grid::covering({0, 0}, {3, 1}, 0.1), 0);
  for (int y = 0; y < g.info.height; ++y) g[{15, y}] = grid::kOccupied;
  g[{15, 5}] = grid::kPassOnly;
  Planner p;
  auto out = p.plan(g, {{0.5, 0.55}, {2.5, 0.55}});
  ASSERT_EQ(out.error, PlanError::kOk) << out.message;
  EXPECT_EQ(out.path.back(), Eigen::Vector2d(2.5, 0.55));
  // A goal in the band moves out of it, to the nearest cell it may stop on.
  g[{24, 5}] = grid::kPassOnly;
  out = p.plan(g, {{0.5, 0.55}, {2.45, 0.55}});
  ASSERT_EQ(out.error, PlanError::kOk) << out.message;
  EXPECT_GT((out.goal - Eigen::Vector2d(2.45, 0.55)).norm(), 0.05);
  EXPECT_LT((out.goal - Eigen::Vector2d(2.45, 0.55)).norm(), 0.15);
  // Only the band within the tolerance: it stays there.
  for (int y = 0; y < g.info.height; ++y)
    for (int x = 16; x < g.info.width; ++x) g[{x, y}] = grid::kPassOnly;
  PlanRequest r{{0.5, 0.55}, {2.45, 0.55}};
  out = p.plan(g, r);
  ASSERT_EQ(out.error, PlanError::kOk) << out.message;
  EXPECT_EQ(out.goal, Eigen::Vector2d(2.45, 0.55));
  // And the wall closed: no path.
  g[{15, 5}] = grid::kOccupied;
  EXPECT_EQ(p.plan(g, r).error, PlanError::kNoPath);
}

TEST(Planner, AnUnseenGoalIsToldFromAnOccupiedOneAndExplorationPlansThroughUnseenFloor) {
  auto g = corridor();
  for (int x = 15; x < g.info.width; ++x)
    for (int y = 3; y < 7; ++y) g[{x, y}] = grid::kUnknown;  // the far half of the corridor not seen yet
  Planner p;
  PlanRequest r{{0.5, 0.5}, {2.5, 0.5}};
  r.goal_tolerance = 0.1;
  auto out = p.plan(g, r);
  EXPECT_EQ(out.error, PlanError::kGoalUnknown);
  EXPECT_NE(out.message.find("not seen yet"), std::string::npos) << out.message;
  r.goal = {2.5, 0.85};  // in the wall
  EXPECT_EQ(p.plan(g, r).error, PlanError::kGoalOccupied);
  r.goal = {2.5, 0.5};
  r.through_unknown = true;
  out = p.plan(g, r);
  ASSERT_EQ(out.error, PlanError::kOk) << out.message;
  EXPECT_EQ(out.path.back(), Eigen::Vector2d(2.5, 0.5));
  // A goal in seen floor behind unseen floor: no path unless exploring.
  for (int y = 3; y < 7; ++y) g[{25, y}] = 0;
  r.goal = {2.55, 0.5};
  r.through_unknown = false;
  EXPECT_EQ(p.plan(g, r).error, PlanError::kNoPath);
}

TEST(Planner, SaysWhyItCannotPlan) {
  init_ompl(7);
  Planner p;
  EXPECT_EQ(p.plan(grid::OccupancyGrid{}, {}).error, PlanError::kNoMap);
  EXPECT_EQ(p.plan(corridor(), {{0.5, 0.5}, {9, 0.5}}).error, PlanError::kInvalid);
  EXPECT_EQ(p.plan(corridor(), {{0.5, 0.5}, {NAN, 0.5}}).error, PlanError::kInvalid);
  PlanRequest r{{0.5, 0.5}, {2.5, 0.5}};
  r.planner = "dijkstra";
  const auto out = p.plan(corridor(), r);
  EXPECT_EQ(out.error, PlanError::kInvalid);
  EXPECT_NE(out.message.find("dijkstra"), std::string::npos);
  PlanRequest far{{0.5, 0.5}, {2.5, 0.5}};
  for (const double t : {double(INFINITY), double(NAN), -0.1}) {
    far.goal_tolerance = t;
    const auto refused = p.plan(corridor(), far);
    EXPECT_EQ(refused.error, PlanError::kInvalid) << t;
    EXPECT_NE(refused.message.find("is not in [0, 10]"), std::string::npos) << refused.message;
  }
  far.goal_tolerance = 0;
  EXPECT_EQ(p.plan(corridor(), far).error, PlanError::kOk) << "a free goal needs no tolerance";
  auto blocked = corridor();
  for (int y = 0; y < 10; ++y) blocked[{15, y}] = 100;
  EXPECT_EQ(p.plan(blocked, {{0.5, 0.5}, {2.5, 0.5}}).error, PlanError::kNoPath);
  r.planner = "rrtconnect";
  r.time_limit = 0.05;
  EXPECT_EQ(p.plan(blocked, r).error, PlanError::kTimeout) << "a sampling planner cannot prove there is no path";
}

TEST(Planner, OmplAndAStarAgreeOnWhatIsReachableInTheKitchen) {
  init_ompl(7);
  const auto cs = eval::perfect_cspace(sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"));
  const Traversability trav;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(cs.info.origin.x(), cs.info.max().x());
  std::uniform_real_distribution<double> uy(cs.info.origin.y(), cs.info.max().y());
  auto sample = [&] {
    while (true) {
      const Eigen::Vector2d p(ux(rng), uy(rng));
      if (trav.free(cs, p)) return p;
    }
  };
  AStar astar;
  int solvable = 0, unsolvable = 0;
  for (int i = 0; i < 12; ++i) {
    const Eigen::Vector2d s = i % 2 ? sample() : Eigen::Vector2d(0, 0), g = sample();
    const bool a = astar.search(cs, cs.info.cell_of(s), cs.info.cell_of(g)).has_value();
    const auto o = plan_with_ompl(cs, trav, "rrtconnect", s, g, a ? 2.0 : 0.2);
    EXPECT_EQ(a, o.solved) << "query " << i << " from (" << s.transpose() << ") to (" << g.transpose() << ")";
    (a ? solvable : unsolvable)++;
    for (std::size_t k = 1; k < o.path.size(); ++k) EXPECT_TRUE(trav.segment_free(cs, o.path[k - 1], o.path[k]));
  }
  EXPECT_GE(solvable, 6);
}

TEST(Planner, PlansFromTheStartToTheJarCounterAndTheTableInTheKitchen) {
  const auto cs = eval::perfect_cspace(sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"));
  Planner p;
  for (const Eigen::Vector2d& goal : {Eigen::Vector2d(1.05, 0.5), Eigen::Vector2d(-0.65, -0.1),
                                     Eigen::Vector2d(0.2, -2.9)}) {
    const auto out = p.plan(cs, {{0, 0}, goal});
    ASSERT_EQ(out.error, PlanError::kOk) << out.message << " to " << goal.transpose();
    for (std::size_t k = 1; k < out.path.size(); ++k)
      EXPECT_TRUE(p.config().astar.traversability.segment_free(cs, out.path[k - 1], out.path[k]));
    EXPECT_GE(out.length, (goal - Eigen::Vector2d(0, 0)).norm() - 1e-9);
  }
}

}  // namespace
}  // namespace tiago::planning
