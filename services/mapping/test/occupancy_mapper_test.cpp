#include "services/mapping/occupancy_mapper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

namespace tiago::mapping {
namespace {

MapperConfig small_map() {
  MapperConfig c;
  c.resolution = 0.1;
  c.min = {-2, -2};
  c.max = {2, 2};
  c.grow = false;
  return c;
}

Scan one_beam(float range, double range_max = 5.6) {
  Scan s;
  s.angle_min = 0;
  s.angle_increment = 0;
  s.range_min = 0.2;
  s.range_max = range_max;
  s.ranges = {range};
  return s;
}

std::int8_t value_at(const OccupancyMapper& m, double x, double y) {
  const auto occ = m.occupancy();
  return occ.at_or(occ.info.cell_of({x, y}), -2);
}

TEST(OccupancyMapper, ABeamFreesTheCellsItCrossesAndMarksTheOneItEndsIn) {
  OccupancyMapper m(small_map());
  for (int i = 0; i < 3; ++i) m.integrate({0.05, 0.05, 0}, one_beam(1.0f));
  for (double x = 0.05; x < 1.0; x += 0.1) EXPECT_EQ(value_at(m, x, 0.05), 0) << x;
  EXPECT_EQ(value_at(m, 1.05, 0.05), 100);
  EXPECT_EQ(value_at(m, 1.25, 0.05), -1) << "nothing is learnt beyond the hit";
  EXPECT_EQ(value_at(m, 0.05, 0.25), -1) << "nor beside the beam";
}

TEST(OccupancyMapper, ABeamThatSawNothingFreesUpToMaximumRangeAndMarksNothing) {
  OccupancyMapper m(small_map());
  for (int i = 0; i < 3; ++i) m.integrate({-1.95, 0.05, 0}, one_beam(std::numeric_limits<float>::infinity(), 1.5));
  EXPECT_EQ(value_at(m, -0.55, 0.05), 0);
  EXPECT_EQ(value_at(m, -0.25, 0.05), -1) << "a no-return says nothing beyond range_max";
  const auto occ = m.occupancy();
  EXPECT_EQ(std::count(occ.data.begin(), occ.data.end(), grid::kOccupied), 0);
}

// A real lidar drops a beam now and then (the simulator, 1 % at level 2).
// Freed to the maximum range, the dropped beams saw through the walls:
// the floor outside the room read as known and free.
TEST(OccupancyMapper, ADroppedBeamBesideReturnsDoesNotSeeThroughTheWall) {
  MapperConfig c = small_map();
  c.resolution = 0.025;
  OccupancyMapper m(c);
  Scan s;
  s.angle_min = -0.05;
  s.angle_increment = 0.01;
  s.range_min = 0.2;
  s.range_max = 5.6;
  // A wall across x = 1.0125 (mid-cell) in front of the lidar at the origin.
  for (int i = 0; i < 11; ++i) s.ranges.push_back(static_cast<float>(1.0125 / std::cos(s.angle_min + i * 0.01)));
  s.ranges[5] = std::numeric_limits<float>::infinity();  // dropped, straight ahead
  s.ranges[6] = std::numeric_limits<float>::infinity();  // and the next one
  for (int k = 0; k < 5; ++k) m.integrate({0, 0, 0}, s);
  EXPECT_EQ(value_at(m, 1.5, 0.0), -1) << "beyond the wall stays unknown";
  EXPECT_EQ(value_at(m, 1.5, 0.01), -1);
  EXPECT_EQ(value_at(m, 0.9, 0.0), 0) << "short of the wall is free";
  EXPECT_EQ(value_at(m, 1.01, -0.005), 100) << "and the wall stays a wall";
  // With nothing returned around it, a no-return is open space.
  OccupancyMapper open(c);
  std::fill(s.ranges.begin(), s.ranges.end(), std::numeric_limits<float>::infinity());
  for (int k = 0; k < 5; ++k) open.integrate({0, 0, 0}, s);
  EXPECT_EQ(value_at(open, 1.5, 0.0), 0);
}

TEST(OccupancyMapper, ReadingsUnderMinimumRangeOrNanTeachNothing) {
  OccupancyMapper m(small_map());
  m.integrate({0, 0, 0}, one_beam(0.1f));
  m.integrate({0, 0, 0}, one_beam(std::nanf("")));
  EXPECT_EQ(m.cells_updated(), 0u);
}

TEST(OccupancyMapper, APoseOrRangeThatIsNotFiniteTeachesNothingAndTheGridStaysBounded) {
  MapperConfig c = small_map();
  c.grow = true;
  c.max_extent = 10;
  OccupancyMapper m(c);
  m.integrate({NAN, 0, 0}, one_beam(1.0f));
  m.integrate({0, 0, 0}, one_beam(std::numeric_limits<float>::infinity(), INFINITY));
  m.integrate({0, 0, 0}, one_beam(50.0f, 100.0));  // would grow the grid to 50 m
  EXPECT_EQ(m.cells_updated(), 0u);
  EXPECT_EQ(m.info().width, 40);
}

TEST(OccupancyMapper, ReadingsOfTheRobotsOwnBodyAreDropped) {
  MapperConfig c = small_map();
  c.body_centre = {-0.2, 0};
  c.body_radius = 0.265;
  OccupancyMapper m(c);
  Scan s = one_beam(0.25f);
  s.angle_min = 2.0;  // backwards, into the body
  m.integrate({0, 0, 0}, s);
  EXPECT_EQ(m.cells_updated(), 0u);
  m.integrate({0, 0, 0}, one_beam(0.3f));  // forwards: a real reading
  EXPECT_GT(m.cells_updated(), 0u);
}

TEST(OccupancyMapper, TheGroundUnderTheRobotIsFree) {
  OccupancyMapper m(small_map());
  m.observe_free_disc({0, 0}, 0.265);
  EXPECT_EQ(value_at(m, 0.15, -0.15), 40) << "one look is evidence, not certainty";
  m.observe_free_disc({0, 0}, 0.265);
  m.observe_free_disc({0, 0}, 0.265);
  EXPECT_EQ(value_at(m, 0.15, -0.15), 0);
  EXPECT_EQ(value_at(m, 0.35, 0), -1);
}

int cells_seen(const OccupancyMapper& m) {
  int seen = 0;
  for (auto v : m.occupancy().data) seen += v >= 0;
  return seen;
}

TEST(OccupancyMapper, DiagonalBeamsLeaveNoGapsInTheFreeSpace) {
  OccupancyMapper m(small_map());
  Scan s = one_beam(1.5f);
  s.angle_min = M_PI / 4;
  m.integrate({0.06, 0.05, 0}, s);
  // Each cell of the walk shares a side with the one before: 1.5 m at 45
  // degrees crosses about 2 * 1.06 / 0.1 cell boundaries.
  EXPECT_GE(cells_seen(m), 21);
  EXPECT_LE(cells_seen(m), 23);
}

TEST(OccupancyMapper, ABeamThroughCellCornersFreesTheCellsOnBothSides) {
  OccupancyMapper m(small_map());
  Scan s = one_beam(1.5f);
  s.angle_min = M_PI / 4;
  m.integrate({0.05, 0.05, 0}, s);  // from a cell centre: through every corner
  EXPECT_EQ(cells_seen(m), 12 + 2 * 11) << "12 cells on the diagonal, two beside each of 11 corners";
}

TEST(OccupancyMapper, GrowsToHoldABeamThatEndsOutsideAndKeepsWhatItKnew) {
  MapperConfig c = small_map();
  c.grow = true;
  OccupancyMapper m(c);
  for (int i = 0; i < 3; ++i) m.integrate({0.05, 0.05, 0}, one_beam(1.0f));
  const auto before = m.info();
  for (int i = 0; i < 3; ++i) m.integrate({0.05, 0.05, M_PI}, one_beam(3.0f));
  EXPECT_GT(m.info().width, before.width);
  EXPECT_LE(m.info().origin.x(), -2.95);
  EXPECT_NEAR(std::remainder(m.info().origin.x() - before.origin.x(), 0.1), 0.0, 1e-9)
      << "the cells keep their places";
  EXPECT_EQ(value_at(m, 1.05, 0.05), 100);
  EXPECT_EQ(value_at(m, -2.95, 0.05), 100);
  EXPECT_EQ(value_at(m, -1.95, 0.05), 0);
}

/// Distances from (x, y) to the walls of the square [-1.51, 1.51]^2 (off the
/// cell boundaries), beam by beam.
Scan scan_in_square(double x, double y, double yaw, int beams) {
  Scan s;
  s.angle_min = -M_PI;
  s.angle_increment = 2 * M_PI / beams;
  s.range_min = 0.05;
  s.range_max = 5.6;
  for (int i = 0; i < beams; ++i) {
    const double a = yaw + s.angle_min + i * s.angle_increment;
    const double dx = std::cos(a), dy = std::sin(a);
    double t = INFINITY;
    if (dx > 1e-12) t = std::min(t, (1.51 - x) / dx);
    if (dx < -1e-12) t = std::min(t, (-1.51 - x) / dx);
    if (dy > 1e-12) t = std::min(t, (1.51 - y) / dy);
    if (dy < -1e-12) t = std::min(t, (-1.51 - y) / dy);
    s.ranges.push_back(static_cast<float>(t));
  }
  return s;
}

TEST(OccupancyMapper, ScansInASquareRoomMapItsWallsAndItsFloor) {
  MapperConfig c;
  c.min = {-2, -2};
  c.max = {2, 2};
  OccupancyMapper m(c);
  for (auto [x, y, yaw] : {std::tuple{0.0, 0.0, 0.0}, {0.7, -0.4, 1.0}, {-0.6, 0.5, 2.5}})
    m.integrate({x, y, yaw}, scan_in_square(x, y, yaw, 1440));
  const auto occ = m.occupancy();
  // The cells that hold a point of the walls.
  std::set<int> wall;
  for (double u = -1.51; u <= 1.51; u += 0.005)
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(u, -1.51), Eigen::Vector2d(u, 1.51), Eigen::Vector2d(-1.51, u),
                                     Eigen::Vector2d(1.51, u)})
      wall.insert(occ.info.index(occ.info.cell_of(p)));
  int wall_hits = 0, floor_wrong = 0;
  for (int i : wall) wall_hits += occ.data[static_cast<std::size_t>(i)] == grid::kOccupied;
  for (int i = 0; i < static_cast<int>(occ.data.size()); ++i) {
    const auto p = occ.info.centre(occ.info.cell(i));
    if (std::max(std::abs(p.x()), std::abs(p.y())) < 1.45) floor_wrong += occ.data[static_cast<std::size_t>(i)] != grid::kFree;
  }
  EXPECT_GT(wall_hits, 0.95 * static_cast<double>(wall.size())) << wall_hits << " of " << wall.size();
  EXPECT_EQ(floor_wrong, 0);
}

}  // namespace
}  // namespace tiago::mapping
