// The height map the arm is checked against: surfaces, lidar obstacles of
// unknown height with their gaps closed, detected objects.
#include "services/manipulation/arm_scene.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace tiago::manipulation {
namespace {

places::Places two_surfaces() {
  return places::parse_places(R"(
surfaces:
  - {name: counter, role: worktop, min: [1.0, -1.0], max: [1.6, 1.0], height: 0.89}
  - {name: table, role: placement, min: [-2.0, -1.0], max: [-1.0, 0.0], height: 0.74}
)");
}

/// A 4 m x 4 m map centred on the origin, all free.
grid::GridInfo map_info() { return grid::covering({-2.5, -2.0}, {2.5, 2.0}, 0.025); }

void occupy(std::vector<std::int8_t>& cells, const grid::GridInfo& info, const Eigen::Vector2d& p) {
  cells[static_cast<std::size_t>(info.index(info.cell_of(p)))] = 100;
}

TEST(ArmScene, SurfacesAreSolidUpToTheirHeightAndNamed) {
  const ArmScene scene(two_surfaces(), {}, {}, {});
  const auto& i = scene.info();
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({1.3, 0.0})), 0.89f);
  EXPECT_EQ(scene.what(i.cell_of({1.3, 0.0})), "counter");
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({-1.5, -0.5})), 0.74f);
  EXPECT_EQ(scene.top(i.cell_of({0.0, 0.0})), ArmScene::kNothing);
  EXPECT_EQ(scene.what(i.cell_of({0.0, 0.0})), "");
  EXPECT_EQ(scene.top(i.cell_of({0.96, 0.0})), ArmScene::kNothing) << "just off the counter's front edge";
  EXPECT_EQ(scene.top({-100, -100}), ArmScene::kNothing) << "outside the grid";
}

TEST(ArmScene, MapObstaclesOffTheSurfacesHaveTheUnknownHeightAndGapsAreClosed) {
  const auto info = map_info();
  std::vector<std::int8_t> cells(info.size(), 0);
  // (Points inside cells, not on their edges, where rounding decides.)
  // Two chair legs 0.38 m apart, a lone post, a return under the counter, unknown space.
  occupy(cells, info, {0.01, -0.99});
  occupy(cells, info, {0.01, -0.61});
  occupy(cells, info, {-0.49, 1.51});
  occupy(cells, info, {1.31, 0.51});
  cells[static_cast<std::size_t>(info.index(info.cell_of({0.51, 1.51})))] = -1;
  SceneConfig config;
  config.unknown_height = 1.8;
  const ArmScene scene(two_surfaces(), info, cells, {}, config);
  const auto& i = scene.info();
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({0.01, -0.99})), 1.8f);
  EXPECT_EQ(scene.kind(i.cell_of({0.01, -0.99})), SourceKind::kMapObstacle);
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({0.01, -0.80})), 1.8f) << "between the legs: the seat and the back";
  EXPECT_EQ(scene.top(i.cell_of({0.31, -0.80})), ArmScene::kNothing) << "beside the chair";
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({-0.49, 1.51})), 1.8f);
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({1.31, 0.51})), 0.89f) << "under a surface the surface stands for it";
  EXPECT_EQ(scene.top(i.cell_of({0.51, 1.51})), ArmScene::kNothing) << "unknown is not an obstacle";

  config.close_gaps = 0;
  const ArmScene open(two_surfaces(), info, cells, {}, config);
  EXPECT_EQ(open.top(open.info().cell_of({0.01, -0.80})), ArmScene::kNothing);

  // Up to twice close_gaps (0.2 m, 8 cells) apart, posts are linked: 16
  // cells between them are filled, 17 are not.
  config.close_gaps = 0.2;
  std::vector<std::int8_t> posts(info.size(), 0);
  for (double x : {-0.99, -0.565, 0.01, 0.46}) occupy(posts, info, {x, -0.01});
  const ArmScene linked(two_surfaces(), info, posts, {}, config);
  EXPECT_FLOAT_EQ(linked.top(linked.info().cell_of({-0.76, -0.01})), 1.8f) << "16 cells between: filled";
  EXPECT_EQ(linked.top(linked.info().cell_of({0.24, -0.01})), ArmScene::kNothing) << "17 cells between: open";
}

// A chair turned by 10 degrees (seed 1 of level 1): the square closing
// leaves its edges open between the legs, where a finger met the seat.
TEST(ArmScene, AChairTurnedAnyWayIsFilledBetweenItsLegs) {
  const auto info = map_info();
  std::vector<std::int8_t> cells(info.size(), 0);
  const Eigen::Vector2d centre(0.0, -0.8);
  const double a = 0.1745;  // rad
  const Eigen::Matrix2d turn = Eigen::Rotation2Dd(a).toRotationMatrix();
  for (const Eigen::Vector2d& leg : {Eigen::Vector2d(0.19, 0.19), Eigen::Vector2d(-0.19, 0.19),
                                    Eigen::Vector2d(-0.19, -0.19), Eigen::Vector2d(0.19, -0.19)})
    occupy(cells, info, centre + turn * leg);
  // The corner of two walls, far from it, is too big to fill.
  for (double d = 0; d <= 1.2; d += 0.025) {
    occupy(cells, info, {-0.5 - d, 0.31});
    occupy(cells, info, {-0.49, 0.3 + d});
  }
  // Points just inside the chair's four edges, from leg to leg.
  std::vector<Eigen::Vector2d> edges;
  for (double u = -0.15; u <= 0.151; u += 0.025)
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(0.17, u), Eigen::Vector2d(-0.17, u), Eigen::Vector2d(u, 0.17),
                                    Eigen::Vector2d(u, -0.17)})
      edges.push_back(centre + turn * p);
  const ArmScene scene(two_surfaces(), info, cells, {});
  const auto& i = scene.info();
  for (const auto& p : edges)
    EXPECT_EQ(scene.kind(i.cell_of(p)), SourceKind::kMapObstacle) << "inside the chair's edge at " << p.transpose();
  EXPECT_EQ(scene.kind(i.cell_of(centre + turn * Eigen::Vector2d(0.3, 0))), SourceKind::kNone) << "beside the chair";
  EXPECT_EQ(scene.kind(i.cell_of({-0.9, 0.7})), SourceKind::kNone) << "the walls' hull is not filled";

  SceneConfig square_only;
  square_only.fill_groups_up_to = 0;
  const ArmScene open(two_surfaces(), info, cells, {}, square_only);
  int open_edges = 0;
  for (const auto& p : edges) open_edges += open.kind(open.info().cell_of(p)) == SourceKind::kNone;
  EXPECT_GT(open_edges, 0) << "the square closing alone fills the turned chair: the test shows nothing";
}

// A chair pushed in under the table's edge (seed 1 of level 1 again): two
// legs under the table, the lidar sees all four, and the seat between the
// edge and the outer legs is the chair's.
TEST(ArmScene, AChairPushedUnderTheTableIsFilledOutToItsOuterLegs) {
  const auto info = map_info();
  std::vector<std::int8_t> cells(info.size(), 0);
  for (const Eigen::Vector2d& leg : {Eigen::Vector2d(-1.14, -0.69), Eigen::Vector2d(-1.14, -0.31),
                                     Eigen::Vector2d(-0.76, -0.69), Eigen::Vector2d(-0.76, -0.31)})
    occupy(cells, info, leg);
  const ArmScene scene(two_surfaces(), info, cells, {});
  EXPECT_EQ(scene.kind(scene.info().cell_of({-0.9, -0.5})), SourceKind::kMapObstacle) << "the seat off the table";
  EXPECT_EQ(scene.kind(scene.info().cell_of({-1.1, -0.5})), SourceKind::kSurface) << "under the table: the table";
  EXPECT_EQ(scene.kind(scene.info().cell_of({-0.6, -0.5})), SourceKind::kNone) << "beyond the chair";

  SceneConfig square_only;
  square_only.fill_groups_up_to = 0;
  const ArmScene open(two_surfaces(), info, cells, {}, square_only);
  EXPECT_EQ(open.kind(open.info().cell_of({-0.9, -0.5})), SourceKind::kNone) << "the test shows nothing";
}

TEST(ArmScene, ObjectsAreColumnsUpToTheirTop) {
  const ArmScene scene(two_surfaces(), {}, {}, {{"jam_red", {1.3, 0.3}, 0.045, 1.0}});
  const auto& i = scene.info();
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({1.3, 0.3})), 1.0f);
  EXPECT_EQ(scene.what(i.cell_of({1.3, 0.3})), "jam_red");
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({1.3, 0.4})), 0.89f);
}

TEST(ArmScene, WhatTheCameraSawAddsWhatStandsAboveTheKnownTops) {
  ArmScene scene(two_surfaces(), {}, {}, {});
  const auto info = map_info();
  std::vector<std::int8_t> cm(info.size(), -1);
  auto see = [&](const Eigen::Vector2d& p, int h) { cm[static_cast<std::size_t>(info.index(info.cell_of(p)))] = static_cast<std::int8_t>(h); };
  see({0.01, -0.99}, 90);   // a chair's back on the floor
  see({-1.49, -0.49}, 75);  // the table top itself, seen from above
  see({-1.39, -0.49}, 85);  // a box on the table
  see({0.51, 0.51}, 2);     // the floor
  see({1.31, 0.51}, 101);   // the jar being grasped, on the counter
  scene.add_seen_heights(info, cm, {{1.30, 0.50}});
  const auto& i = scene.info();
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({0.01, -0.99})), 0.90f);
  EXPECT_EQ(scene.kind(i.cell_of({0.01, -0.99})), SourceKind::kSeen);
  EXPECT_EQ(scene.what(i.cell_of({0.01, -0.99})), "something the camera saw");
  EXPECT_EQ(scene.kind(i.cell_of({-1.49, -0.49})), SourceKind::kSurface) << "within the camera's noise of the table";
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({-1.39, -0.49})), 0.85f);
  EXPECT_EQ(scene.top(i.cell_of({0.51, 0.51})), ArmScene::kNothing);
  EXPECT_FLOAT_EQ(scene.top(i.cell_of({1.31, 0.51})), 0.89f) << "cleared: the counter only";
  EXPECT_THROW(scene.add_seen_heights(info, std::vector<std::int8_t>(3, 0)), std::invalid_argument);
}

TEST(ArmScene, ASurfacesEdgeSeenAFewCentimetresOutIsTheSurface) {
  ArmScene scene(two_surfaces(), {}, {}, {});
  const auto info = map_info();
  std::vector<std::int8_t> cm(info.size(), -1);
  auto see = [&](const Eigen::Vector2d& p, int h) { cm[static_cast<std::size_t>(info.index(info.cell_of(p)))] = static_cast<std::int8_t>(h); };
  // The counter's edge is at x = 1.0, its top at 0.89 m.
  see({0.94, 0.51}, 89);   // its edge, from a pose known to a centimetre or two
  see({0.94, 0.21}, 100);  // something higher, just as near
  see({0.80, 0.51}, 89);   // as high, but 20 cm out: something else
  scene.add_seen_heights(info, cm);
  // The highest top the scene holds within half a cell of p (its cells and
  // the height map's need not line up).
  auto top_at = [&](const Eigen::Vector2d& p) {
    float t = ArmScene::kNothing;
    for (double dx : {-0.012, 0.0, 0.012})
      for (double dy : {-0.012, 0.0, 0.012}) t = std::max(t, scene.top(scene.info().cell_of(p + Eigen::Vector2d(dx, dy))));
    return t;
  };
  EXPECT_EQ(top_at({0.94, 0.51}), ArmScene::kNothing);
  EXPECT_FLOAT_EQ(top_at({0.94, 0.21}), 1.00f);
  EXPECT_FLOAT_EQ(top_at({0.80, 0.51}), 0.89f);
}

// Level 2, seed 1: cereal_box_2 (0.08 x 0.20 m, yaw 0) stands with its
// corner 1 cm from the honey jar. Its detection is a column of the box's
// half thickness; the faces the camera saw beyond that are the box too.
TEST(ArmScene, ABoxsFacesSeenBesideItsDetectedColumnAreTheBox) {
  ArmScene scene(two_surfaces(), {}, {}, {{"cereal_yellow", {1.3, 0.3}, 0.04, 1.19}});
  const auto info = map_info();
  std::vector<std::int8_t> cm(info.size(), -1);
  const Eigen::Vector2d corner{1.26, 0.21};  // 0.1 m from the box's middle
  cm[static_cast<std::size_t>(info.index(info.cell_of(corner)))] = 119;
  scene.add_seen_heights(info, cm);
  float top = ArmScene::kNothing;
  for (double dx : {-0.012, 0.0, 0.012})
    for (double dy : {-0.012, 0.0, 0.012})
      top = std::max(top, scene.top(scene.info().cell_of(corner + Eigen::Vector2d(dx, dy))));
  EXPECT_FLOAT_EQ(top, 1.19f);
  EXPECT_DOUBLE_EQ(scene.margin(SourceKind::kSeen), SceneConfig{}.seen_margin);
}

TEST(ArmScene, AMapOfTheWrongSizeIsRefused) {
  EXPECT_THROW(ArmScene(two_surfaces(), map_info(), std::vector<std::int8_t>(10, 0), {}), std::invalid_argument);
  SceneConfig bad;
  bad.resolution = 0;
  EXPECT_THROW(ArmScene(two_surfaces(), {}, {}, {}, bad), std::invalid_argument);
  EXPECT_TRUE(ArmScene(places::Places{}, {}, {}, {}).empty());
}

}  // namespace
}  // namespace tiago::manipulation
