// What the camera cannot see on a worktop: a jar behind a box.
#include "services/bt/sight.hpp"

#include <gtest/gtest.h>

namespace tiago::bt {
namespace {

// A cereal box (its half thickness) 0.15 m in front of a spot at the back
// of a worktop (level 2, seed 5: jam_purple behind cereal_box_3, "not
// found after 6 views").
const std::vector<SightBlocker> kBox{{{1.86, -0.61}, 0.04}};
const Eigen::Vector2d kSpot{2.0, -0.66};

TEST(Sight, ASpotBehindABoxIsHiddenFromInFrontButNotFromTheSide) {
  EXPECT_TRUE(hidden({0.8, -0.5}, kSpot, kBox, 0.045)) << "from the front, over the box";
  EXPECT_FALSE(hidden({1.3, 0.6}, kSpot, kBox, 0.045)) << "from along the worktop, north";
  EXPECT_FALSE(hidden({1.2, -1.6}, kSpot, kBox, 0.045)) << "from along the worktop, south";
}

// Level 2, seed 15: a worktop sample 0.107 m behind cereal_box_3, with
// jam_purple behind the box; the sample was counted as seen from in front.
TEST(Sight, ABoxJustClearOfTheSpotHidesIt) {
  const std::vector<SightBlocker> box{{{1.86, -0.607}, 0.04}};
  const Eigen::Vector2d spot{1.95, -0.665};
  ASSERT_GT((box[0].centre - spot).norm(), 0.04 + 0.045);
  EXPECT_TRUE(hidden({0.8, -0.0}, spot, box, 0.045));
}

TEST(Sight, WhatStandsAtTheSpotOrBehindItHidesNothing) {
  EXPECT_FALSE(hidden({0.8, -0.66}, kSpot, {{{1.95, -0.66}, 0.10}}, 0.045)) << "at the spot";
  EXPECT_FALSE(hidden({0.8, -0.66}, kSpot, {{{1.92, -0.66}, 0.04}}, 0.045)) << "touching the jar there";
  EXPECT_FALSE(hidden({0.8, -0.66}, kSpot, {{{2.3, -0.66}, 0.10}}, 0.045)) << "beyond it";
  EXPECT_FALSE(hidden({0.8, -0.66}, kSpot, {{{0.5, -0.66}, 0.10}}, 0.045)) << "behind the eye";
  EXPECT_FALSE(hidden(kSpot, kSpot, kBox, 0.045)) << "no line at all";
  EXPECT_FALSE(hidden({0.8, -0.5}, kSpot, {}, 0.045));
}

}  // namespace
}  // namespace tiago::bt
