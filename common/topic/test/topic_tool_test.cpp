// The commands' helpers: topic names as the user gives them, hz's
// statistics of one window of arrivals.
#include "common/topic/topic_tool.hpp"

#include <gtest/gtest.h>

namespace tiago::topic {
namespace {

TEST(TopicToolHelpers, TopicNamesAreShownWithoutRos2sPrefix) {
  EXPECT_EQ(user_topic("rt/scan"), "scan");
  EXPECT_EQ(user_topic("rq/planRequest"), "rq/planRequest");
}

TEST(TopicToolHelpers, RateStatsOfAWindow) {
  auto s = rate_stats({0.1, 0.2, 0.3, 0.4}, 0.0);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->rate, 10.0, 1e-9);
  EXPECT_NEAR(s->min_s, 0.1, 1e-9);
  EXPECT_NEAR(s->max_s, 0.1, 1e-9);
  EXPECT_NEAR(s->std_dev_s, 0.0, 1e-9);
  EXPECT_EQ(s->messages, 4u);
  s = rate_stats({1.0, 1.5}, std::nullopt);  // one interval of 0.5 s
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->rate, 2.0, 1e-9);
  EXPECT_FALSE(rate_stats({1.0}, std::nullopt));
  EXPECT_FALSE(rate_stats({}, 1.0));
}

}  // namespace
}  // namespace tiago::topic
