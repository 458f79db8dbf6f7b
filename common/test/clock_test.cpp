#include "common/clock.hpp"

#include <gtest/gtest.h>

namespace tiago {
namespace {

TEST(ManualClock, MovesOnlyWhenAdvanced) {
  ManualClock c(std::chrono::seconds(3));
  EXPECT_EQ(c.now(), std::chrono::seconds(3));
  c.advance(std::chrono::milliseconds(10));
  EXPECT_EQ(c.now(), std::chrono::milliseconds(3010));
}

TEST(SteadyClock, NeverGoesBackwards) {
  SteadyClock c;
  auto a = c.now();
  auto b = c.now();
  EXPECT_GE(b, a);
  EXPECT_GE(a, Nanos{0});
}

TEST(Seconds, ConvertBothWays) {
  EXPECT_DOUBLE_EQ(to_seconds(std::chrono::milliseconds(1500)), 1.5);
  EXPECT_EQ(from_seconds(0.25), std::chrono::milliseconds(250));
}

}  // namespace
}  // namespace tiago
