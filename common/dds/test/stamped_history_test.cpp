#include "common/dds/stamped_history.hpp"

#include <gtest/gtest.h>

namespace tiago::dds {
namespace {

using namespace std::chrono_literals;

geometry_msgs::msg::PointStamped at(Nanos t, double x) {
  geometry_msgs::msg::PointStamped m;
  m.header().stamp(to_msg(t));
  m.point().x(x);
  return m;
}

TEST(StampedHistory, GivesTheNewestMessageStampedAtOrBeforeATimeWhateverTheOrderTheyCameIn) {
  StampedHistory<geometry_msgs::msg::PointStamped> h(4);
  EXPECT_EQ(h.as_of(1s), nullptr) << "nothing arrived";
  h.add(at(500ms, 1));
  h.add(at(1000ms, 3));
  h.add(at(750ms, 2));  // late
  EXPECT_EQ(h.as_of(400ms), nullptr) << "all newer";
  EXPECT_EQ(h.as_of(500ms)->point().x(), 1);
  EXPECT_EQ(h.as_of(999ms)->point().x(), 2);
  EXPECT_EQ(h.as_of(5s)->point().x(), 3);
  EXPECT_EQ(h.newest()->point().x(), 3);
  h.add(at(750ms, 2.5));  // the same stamp again replaces it
  EXPECT_EQ(h.size(), 3u);
  EXPECT_EQ(h.as_of(800ms)->point().x(), 2.5);
}

TEST(StampedHistory, KeepsOnlyItsDepthAndDropsTheOldest) {
  StampedHistory<geometry_msgs::msg::PointStamped> h(2);
  h.add(at(1s, 1));
  h.add(at(2s, 2));
  h.add(at(3s, 3));
  EXPECT_EQ(h.size(), 2u);
  EXPECT_EQ(h.as_of(1500ms), nullptr) << "the one of 1 s is gone";
  EXPECT_EQ(h.as_of(2500ms)->point().x(), 2);
  EXPECT_THROW(StampedHistory<geometry_msgs::msg::PointStamped>(0), std::invalid_argument);
}

TEST(StampedHistory, SaysWhenItsDepthCannotReachBackToATime) {
  StampedHistory<geometry_msgs::msg::PointStamped> h(3);
  h.add(at(1s, 1));
  EXPECT_FALSE(h.too_shallow_for(500ms)) << "not full: nothing older has come yet";
  h.add(at(1010ms, 2));
  h.add(at(1020ms, 3));
  h.add(at(1030ms, 4));
  EXPECT_TRUE(h.too_shallow_for(500ms)) << "full, and 0.5 s is older than all three";
  EXPECT_EQ(h.as_of(500ms), nullptr);
  EXPECT_FALSE(h.too_shallow_for(1015ms));
  EXPECT_EQ(h.span(), std::chrono::milliseconds(20));
}

}  // namespace
}  // namespace tiago::dds
