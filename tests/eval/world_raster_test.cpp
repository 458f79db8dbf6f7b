#include "tests/eval/world_raster.hpp"

#include <gtest/gtest.h>

namespace tiago::eval {
namespace {

sim::World two_boxes() {
  return sim::parse_world(R"(
name: test
bounds: {min: [0, 0], max: [2, 2]}
fixtures:
  - {name: low, size: [0.4, 0.4, 0.2], position: [0.5, 0.5, 0.1]}
  - {name: high, size: [0.5, 0.5, 0.2], position: [1.5, 1.5, 1.0]}
)");
}

TEST(WorldRaster, DrawsTheFixturesThatCrossTheCutAndOnlyThose) {
  const auto w = two_boxes();
  const auto r = rasterise(w, grid::covering(w.min, w.max, 0.1), 0.1);
  // The low box spans 0.3..0.7: cells 3..6; cell 7 only touches its edge.
  EXPECT_EQ((r[grid::Cell{3, 3}]), 100);
  EXPECT_EQ((r[grid::Cell{6, 5}]), 100);
  EXPECT_EQ((r[grid::Cell{7, 5}]), 0);
  EXPECT_EQ((r[grid::Cell{2, 2}]), 0);
  EXPECT_EQ((r[grid::Cell{15, 15}]), 0) << "the high box is above the cut";
  EXPECT_EQ(std::count(r.data.begin(), r.data.end(), grid::kOccupied), 16);
}

TEST(WorldRaster, AMapOfTheVisibleFacesScoresOneAndAStrayCellLowersIt) {
  const auto w = two_boxes();
  const auto info = grid::covering(w.min, w.max, 0.1);
  const auto r = rasterise(w, info, 0.1);
  // A map that knows the whole floor and marks the box's outer ring.
  grid::OccupancyGrid map(info, grid::kFree);
  for (int y = 0; y < info.height; ++y)
    for (int x = 0; x < info.width; ++x)
      if (r[{x, y}] == 100 && (x == 3 || x == 6 || y == 3 || y == 6)) map[{x, y}] = 100;
  auto a = compare(map, r, {1.9, 1.9});
  EXPECT_EQ(a.world_visible, 12u);
  EXPECT_DOUBLE_EQ(a.iou, 1.0);
  EXPECT_NEAR(a.coverage, 1.0, 1e-12);
  map[{15, 15}] = 100;
  a = compare(map, r, {1.9, 1.9});
  EXPECT_DOUBLE_EQ(a.iou, 12.0 / 13.0);
  map[{3, 4}] = 0;  // a face cell missed, but its neighbours are there
  EXPECT_DOUBLE_EQ(compare(map, r, {1.9, 1.9}).iou, 12.0 / 13.0);
  EXPECT_DOUBLE_EQ(compare(map, r, {1.9, 1.9}, 0).iou, 11.0 / 13.0) << "no tolerance";
  map[{2, 4}] = 100;  // beside the face: within the tolerance, not wrong
  EXPECT_DOUBLE_EQ(compare(map, r, {1.9, 1.9}).iou, 12.0 / 13.0);
  EXPECT_DOUBLE_EQ(compare(map, r, {1.9, 1.9}, 0).iou, 11.0 / 14.0);
}

TEST(WorldRaster, UnseenFacesDoNotCount) {
  const auto w = two_boxes();
  const auto info = grid::covering(w.min, w.max, 0.1);
  const auto r = rasterise(w, info, 0.1);
  grid::OccupancyGrid map(info, grid::kUnknown);
  for (int y = 0; y < info.height; ++y)
    for (int x = 10; x < info.width; ++x) map[{x, y}] = 0;  // only the right side was seen
  const auto a = compare(map, r, {1.9, 1.9});
  EXPECT_EQ(a.world_visible, 0u);
  EXPECT_LT(a.coverage, 0.7);
}

TEST(WorldRaster, TheKitchenCutAtLidarHeightHasItsWallsAndTableLegs) {
  const auto w = sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  const auto info = grid::covering(w.min, w.max, 0.025);
  const auto r = rasterise(w, info, eval::kLidarHeight);
  EXPECT_EQ(r[info.cell_of({2.3, 0.0})], 100) << "east wall";
  EXPECT_EQ(r[info.cell_of({-1.10, -2.28})], 100) << "a table leg";
  EXPECT_EQ(r[info.cell_of({-0.65, -1.43})], 0) << "under the table";
  EXPECT_EQ(r[info.cell_of({0.0, 0.0})], 0) << "the start";
}

}  // namespace
}  // namespace tiago::eval
