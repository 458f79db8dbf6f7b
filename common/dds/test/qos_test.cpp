#include "common/dds/qos.hpp"

#include <gtest/gtest.h>

namespace tiago::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

TEST(Qos, SensorIsBestEffortKeepLast) {
  fdds::DataReaderQos r;
  apply(Qos::sensor(3), r);
  EXPECT_EQ(r.reliability().kind, fdds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(r.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(r.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(r.history().depth, 3);
}

TEST(Qos, ReliableIsReliableVolatile) {
  fdds::DataWriterQos w;
  apply(Qos::reliable(), w);
  EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, fdds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(w.history().depth, 10);
}

TEST(Qos, LatchedIsReliableTransientLocalKeepLastOne) {
  fdds::DataWriterQos w;
  apply(Qos::latched(), w);
  EXPECT_EQ(w.reliability().kind, fdds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(w.durability().kind, fdds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(w.history().kind, fdds::KEEP_LAST_HISTORY_QOS);
  EXPECT_EQ(w.history().depth, 1);
}

TEST(Qos, LivelinessIsRos2sDefaultSoThatItsWritersMatchOurReaders) {
  // A ROS 2 publisher offers automatic liveliness with an infinite lease;
  // a reader matches only a writer whose lease is at most its own.
  fdds::DataReaderQos r;
  for (const Qos& preset : {Qos::sensor(), Qos::reliable(), Qos::latched()}) {
    apply(preset, r);
    EXPECT_EQ(r.liveliness().kind, fdds::AUTOMATIC_LIVELINESS_QOS) << preset.describe();
    EXPECT_EQ(r.liveliness().lease_duration, eprosima::fastrtps::c_TimeInfinite) << preset.describe();
  }
}

TEST(Qos, KeepsPoliciesItDoesNotOwn) {
  fdds::DataWriterQos w;
  w.publish_mode().kind = fdds::ASYNCHRONOUS_PUBLISH_MODE;
  w.deadline().period = eprosima::fastrtps::Duration_t(0.5);
  apply(Qos::reliable(), w);
  EXPECT_EQ(w.publish_mode().kind, fdds::ASYNCHRONOUS_PUBLISH_MODE);
  EXPECT_DOUBLE_EQ(w.deadline().period.to_ns() * 1e-9, 0.5);
}

TEST(Qos, RejectsDepthBelowOne) {
  fdds::DataWriterQos w;
  EXPECT_THROW(apply(Qos{Qos::Reliability::kReliable, Qos::Durability::kVolatile, 0}, w), std::invalid_argument);
}

TEST(Qos, DescribesItself) {
  EXPECT_EQ(Qos::latched().describe(), "reliable, transient local, keep last 1");
  EXPECT_EQ(Qos::sensor(2).describe(), "best effort, volatile, keep last 2");
}

}  // namespace
}  // namespace tiago::dds
