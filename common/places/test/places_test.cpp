#include "common/places/places.hpp"

#include "common/config.hpp"

#include <gtest/gtest.h>

namespace tiago::places {
namespace {

TEST(Places, TheKitchenFileNamesTwoWorktopsAndTheTableTheJarsGoTo) {
  const auto p = load_places();
  ASSERT_EQ(p.with_role("worktop").size(), 2u);
  EXPECT_EQ(p.placement().name, "kitchen_table");
  EXPECT_DOUBLE_EQ(p.placement().height, 0.74);
  const Surface* s = p.under({1.7, 0.7});  // where the stock honey jar stands
  ASSERT_NE(s, nullptr);
  EXPECT_EQ(s->name, "east_counter");
  EXPECT_EQ(p.under({0.0, 0.0}), nullptr);
}

// Level 1, seed 12: tracks of jam_red made while it was lowered onto the
// table (at z 1.09 and 0.95) were obstacles after it was let go.
TEST(Places, AJarStandsOnTheTopUnderItAndNotInMidAir) {
  const auto p = load_places();
  const double half = 0.115 / 2;
  EXPECT_EQ(p.standing_on({-0.96, -0.61, 0.74 + half + 0.005}, half), &p.placement());
  EXPECT_EQ(p.standing_on({-0.96, -0.61, 1.09}, half), nullptr);
  EXPECT_EQ(p.standing_on({-0.96, -0.61, 0.946}, half), nullptr);
  EXPECT_EQ(p.standing_on({0.0, 0.0, 0.74 + half}, half), nullptr) << "on no surface";
}

TEST(Places, DistanceIsZeroOnTheTopAndGrowsOutside) {
  const auto p = parse_places("surfaces: [{name: t, role: placement, min: [0, 0], max: [1, 2], height: 0.7}]");
  const auto& t = p.placement();
  EXPECT_DOUBLE_EQ(t.distance({0.5, 1.0}), 0.0);
  EXPECT_DOUBLE_EQ(t.distance({1.5, 1.0}), 0.5);
  EXPECT_NEAR(t.distance({-0.3, -0.4}), 0.5, 1e-12);
  EXPECT_TRUE(t.contains({0.5, 1.0}, 0.4));
  EXPECT_FALSE(t.contains({0.5, 1.0}, 0.6));
}

void expect_rejected(const std::string& yaml, const std::string& needle) {
  try {
    parse_places(yaml, "bad.yaml");
    FAIL() << "accepted: " << yaml;
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

TEST(Places, BadFilesAreRejectedNamingTheKey) {
  expect_rejected("surfaces: [{name: t, role: worktop, min: [0, 0], max: [1, 1], height: 0.9}]", "placement");
  expect_rejected("surfaces: [{name: t, role: placement, min: [0, 0], max: [0, 1], height: 0.7}]", "not above");
  expect_rejected("surfaces: [{name: t, role: placement, min: [0, 0], max: [1, 1], height: 3}]", "height");
  expect_rejected("surfaces: [{name: t, role: table, min: [0, 0], max: [1, 1], height: 0.7}]", "role");
  expect_rejected("surfaces: [{name: t, role: placement, min: [0], max: [1, 1], height: 0.7}]", "min");
  expect_rejected("surfaces: [{name: t, role: placement, min: [0, 0], max: [1, 1], height: 0.7},"
                  " {name: t, role: other, min: [2, 2], max: [3, 3], height: 0.7}]",
                  "repeats");
  expect_rejected("surfaces: [{name: t, role: placement, min: [0, 0], max: [1, .nan], height: 0.7}]", "max");
}

}  // namespace
}  // namespace tiago::places
