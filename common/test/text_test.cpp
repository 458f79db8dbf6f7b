#include "common/text.hpp"

#include <gtest/gtest.h>

namespace tiago::text {
namespace {

TEST(Text, EveryNumberWithItsSignPointAndExponentIsOneHash) {
  EXPECT_EQ(numbers_as_hash("arm_4_link would touch east_counter at (1.45, -0.25, 0.91) (32 IK solutions tried)"),
            "arm_#_link would touch east_counter at (#, #, #) (# IK solutions tried)");
  EXPECT_EQ(numbers_as_hash("closest 1e-05 m, 0.0022 rad"), "closest # m, # rad");
  EXPECT_EQ(numbers_as_hash("a - b, -x, t = 12.5 s"), "a - b, -x, t = # s");
  EXPECT_EQ(numbers_as_hash(""), "");
}

}  // namespace
}  // namespace tiago::text
