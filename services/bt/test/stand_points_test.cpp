#include "services/bt/stand_points.hpp"

#include "services/bt/frontiers.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

namespace tiago::bt {
namespace {

/// 4 m x 4 m of free floor with a counter along the east wall (x > 3): the
/// cspace forbids centres within 0.3 m of it.
grid::OccupancyGrid room_with_counter() {
  grid::OccupancyGrid g(grid::covering({0, 0}, {4, 4}, 0.05), grid::kFree);
  for (int y = 0; y < g.info.height; ++y)
    for (int x = 0; x < g.info.width; ++x)
      if (g.info.centre({x, y}).x() > 2.7) g[{x, y}] = grid::kOccupied;
  return g;
}

ReachCheck within(double reach, Eigen::Vector2d target = {3.2, 2.0}) {
  return [reach, target](const Eigen::Vector3d& pose, std::string& why) -> std::optional<double> {
    const double d = (target - pose.head<2>()).norm();
    if (d > reach) {
      why = fmt::format("too far: {:.2f} m", d);
      return std::nullopt;
    }
    return d;
  };
}

TEST(StandPoints, TheNearestFreePoseTheArmAcceptsWins) {
  const auto g = room_with_counter();
  const auto walk = walk_distances(g, {0.5, 2.0}, 100, 0.5);
  const auto c = choose_stand(g, walk, {3.2, 2.0}, StandConfig{}, within(0.9));
  ASSERT_TRUE(c.best);
  EXPECT_LE(c.best->pose.x(), 2.7);          // in front of the counter
  EXPECT_NEAR(c.best->pose.y(), 2.0, 0.35);  // roughly facing the target
  EXPECT_GT(c.free, 0);
  EXPECT_LE(c.checked, StandConfig{}.max_checks);
  // Facing the target, less the offset of the candidate.
  const double facing = std::atan2(2.0 - c.best->pose.y(), 3.2 - c.best->pose.x());
  EXPECT_LT(std::abs(std::remainder(c.best->pose.z() - facing, 2 * M_PI)), 0.26);
}

// Level 1, seeds 3 and 20: a jar deep in the corner of two counters, at
// the arm's reach from the corner of free floor in front of them.
TEST(StandPoints, AJarInACornerIsReachedFromTheCornerOfTheFreeFloor) {
  grid::OccupancyGrid g(grid::covering({0, 0}, {4, 4}, 0.05), grid::kFree);
  for (int y = 0; y < g.info.height; ++y)
    for (int x = 0; x < g.info.width; ++x)
      if (g.info.centre({x, y}).x() > 2.7 || g.info.centre({x, y}).y() > 2.7) g[{x, y}] = grid::kOccupied;
  const Eigen::Vector2d jar{3.5, 3.1};  // 0.89 m from the corner (2.7, 2.7)
  const auto walk = walk_distances(g, {0.5, 0.5}, 100, 0.5);
  StandConfig rings_only;
  rings_only.nearest_directions = 0;
  EXPECT_FALSE(choose_stand(g, walk, jar, rings_only, within(0.92, jar)).best)
      << "no ring crosses the sliver of floor within 0.92 m";
  const auto c = choose_stand(g, walk, jar, StandConfig{}, within(0.92, jar));
  ASSERT_TRUE(c.best) << explain(c, StandConfig{}, "x");
  EXPECT_LE((c.best->pose.head<2>() - jar).norm(), 0.92);
}

TEST(StandPoints, AnArmThatCannotReachGivesTheReason) {
  const auto g = room_with_counter();
  const auto walk = walk_distances(g, {0.5, 2.0}, 100, 0.5);
  const auto c = choose_stand(g, walk, {3.2, 2.0}, StandConfig{}, within(0.3));
  EXPECT_FALSE(c.best);
  const auto why = explain(c, StandConfig{}, "an IK solution for the grasp");
  EXPECT_NE(why.find("no stand-point within 1.05 m has an IK solution for the grasp"), std::string::npos) << why;
  // Every refusal was of one kind: counted together, numbers left out.
  EXPECT_NE(why.find(fmt::format("{} of them: too far: # m", c.checked)), std::string::npos) << why;
  EXPECT_NE(why.find("the last: too far: "), std::string::npos) << why;
  EXPECT_EQ(refusal_kind("arm_4_link would touch east_counter at (1.45, -0.25, 0.91) (32 IK solutions tried)"),
            "arm_#_link would touch east_counter at (#, #, #) (# IK solutions tried)");
}

TEST(StandPoints, ASideBlockedByANeighbourDoesNotSpendEveryCheck) {
  const auto g = room_with_counter();
  // The robot comes from the south-west; a jar just south of the target
  // blocks every approach but from the north.
  const auto walk = walk_distances(g, {0.5, 0.5}, 100, 0.5);
  const auto blocked = [](const Eigen::Vector3d& pose, std::string& why) -> std::optional<double> {
    if (pose.y() < 2.3) {
      why = "the pre-grasp pose would touch the neighbour";
      return std::nullopt;
    }
    return (Eigen::Vector2d(3.2, 2.0) - pose.head<2>()).norm() <= 0.9 ? std::optional<double>(1.0) : std::nullopt;
  };
  StandConfig cheapest_only;
  cheapest_only.sector_refusals = 1000;
  const auto old = choose_stand(g, walk, {3.2, 2.0}, cheapest_only, blocked);
  EXPECT_FALSE(old.best) << "the 40 cheapest candidates are all south of the target";
  const auto c = choose_stand(g, walk, {3.2, 2.0}, StandConfig{}, blocked);
  ASSERT_TRUE(c.best) << explain(c, StandConfig{}, "x");
  EXPECT_GE(c.best->pose.y(), 2.3);
  EXPECT_LE(c.checked, StandConfig{}.max_checks);
}

TEST(StandPoints, APoseInTheMarginIsApproachedStraightFromOneOutsideIt) {
  const auto g = room_with_counter();
  const auto walk = walk_distances(g, {0.5, 2.0}, 100, 0.5);
  // A jar 0.4 m deep on the counter (x = 3), the arm reaching 0.65 m: from
  // where the cspace lets the centre be (x <= 2.7), 0.7 m is the nearest.
  const Eigen::Vector2d jar(3.4, 2.0);
  const auto without = choose_stand(g, walk, jar, StandConfig{}, within(0.65, jar));
  EXPECT_FALSE(without.best);
  // The footprint itself clears the counter with its centre up to x = 2.85.
  const auto footprint = [](const Eigen::Vector2d& p) { return p.x() <= 2.85; };
  const auto c = choose_stand(g, walk, jar, StandConfig{}, within(0.65, jar), footprint);
  ASSERT_TRUE(c.best) << explain(c, StandConfig{}, "x");
  const auto& s = *c.best;
  EXPECT_GT(s.pose.x(), 2.7);
  EXPECT_LE(s.pose.x(), 2.85);
  EXPECT_GT(s.closer, 0);
  EXPECT_LE(s.closer, StandConfig{}.approach + 1e-9);
  EXPECT_LE(s.approach.x(), 2.7) << "driven to: the cspace allows it";
  EXPECT_EQ(s.approach.z(), s.pose.z()) << "the same heading: no turn on the way in";
  const Eigen::Vector2d ahead(std::cos(s.pose.z()), std::sin(s.pose.z()));
  EXPECT_LT((s.approach.head<2>() + s.closer * ahead - s.pose.head<2>()).norm(), 1e-9) << "straight ahead";
  // A footprint that touches something on the way in is no approach.
  const auto blocked = [](const Eigen::Vector2d& p) { return p.x() <= 2.85 && std::abs(p.y() - 2.0) > 0.4; };
  EXPECT_FALSE(choose_stand(g, walk, jar, StandConfig{}, within(0.65, jar), blocked).best);
}

// PlaceSpot rates up to 24 spots, each from up to 12 stand poses; a
// refused pose costs the joint planner's whole budget (20-40 s of the
// tree's time per place at 2d5201e). A pose that could not beat a stand
// the caller already has is not checked, and the answer is the same.
TEST(StandPoints, APoseThatCannotBeatTheCallersStandIsNotChecked) {
  const auto g = room_with_counter();
  const auto walk = walk_distances(g, {0.5, 2.0}, 100, 0.5);
  int calls = 0;
  const auto counted = [&](const Eigen::Vector3d& pose, std::string& why) {
    ++calls;
    return within(0.9)(pose, why);
  };
  const auto all = choose_stand(g, walk, {3.2, 2.0}, StandConfig{}, counted);
  ASSERT_TRUE(all.best);
  const int all_calls = calls;
  EXPECT_EQ(all_calls, StandConfig{}.enough) << "the cheapest four pass";

  // A bound just above the best's cost: fewer checks, the same best.
  StandConfig bounded;
  bounded.beat = all.best->cost - StandConfig{}.arm_weight * all.best->arm + 1e-9;
  calls = 0;
  const auto some = choose_stand(g, walk, {3.2, 2.0}, bounded, counted);
  ASSERT_TRUE(some.best);
  EXPECT_LT(calls, all_calls);
  EXPECT_EQ(some.best->pose, all.best->pose);

  // A bound no pose's walk is below: nothing is checked, nothing chosen.
  bounded.beat = 0;
  calls = 0;
  EXPECT_FALSE(choose_stand(g, walk, {3.2, 2.0}, bounded, counted).best);
  EXPECT_EQ(calls, 0);
}

TEST(StandPoints, OnlyThePassesAskedForRun) {
  const auto g = room_with_counter();
  const auto walk = walk_distances(g, {0.5, 2.0}, 100, 0.5);
  const Eigen::Vector2d jar(3.4, 2.0);  // reached only from the margin, as below
  const auto footprint = [](const Eigen::Vector2d& p) { return p.x() <= 2.85; };
  StandConfig inside_only;
  inside_only.outside = false;
  int calls = 0;
  const auto counted = [&](const Eigen::Vector3d& pose, std::string& why) {
    ++calls;
    return within(0.65, jar)(pose, why);
  };
  const auto c = choose_stand(g, walk, jar, inside_only, counted, footprint);
  ASSERT_TRUE(c.best);
  EXPECT_GT(c.best->closer, 0);
  EXPECT_EQ(calls, c.checked);
  const auto both = choose_stand(g, walk, jar, StandConfig{}, counted, footprint);
  ASSERT_TRUE(both.best);
  EXPECT_EQ(both.best->pose, c.best->pose);
  EXPECT_EQ(both.checked, c.checked + StandConfig{}.max_checks) << "the outside pass spent its budget in vain";
  StandConfig outside_only;
  outside_only.inside = false;
  EXPECT_FALSE(choose_stand(g, walk, jar, outside_only, counted, footprint).best);
}

TEST(StandPoints, FloorThatCannotBeDrivenToIsNotChosen) {
  auto g = room_with_counter();
  // A wall closing the counter's side off from the robot.
  for (int y = 0; y < g.info.height; ++y) g[{40, y}] = grid::kOccupied;
  const auto walk = walk_distances(g, {0.5, 2.0}, 100, 0.5);
  const auto c = choose_stand(g, walk, {3.2, 2.0}, StandConfig{}, within(0.9));
  EXPECT_FALSE(c.best);
  EXPECT_GT(c.free, 0);
  EXPECT_EQ(c.reachable, 0);
  EXPECT_NE(explain(c, StandConfig{}, "x").find("can be driven to"), std::string::npos);
}

}  // namespace
}  // namespace tiago::bt
