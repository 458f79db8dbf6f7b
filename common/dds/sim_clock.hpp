#pragma once
/// @file
/// Simulation time from the `clock` topic, and conversions between
/// tiago::Nanos and builtin_interfaces/Time.

#include "common/clock.hpp"
#include "common/dds/types.hpp"

namespace tiago::dds {

builtin_interfaces::msg::Time to_msg(Nanos t);
Nanos from_msg(const builtin_interfaces::msg::Time& t);

/// The newest time published on rt/clock; 0 until the first message.
class SimClock final : public Clock {
 public:
  explicit SimClock(Node& node);
  Nanos now() const override { return Nanos{now_.load()}; }
  /// Messages received so far.
  std::uint64_t ticks() const { return ticks_.load(); }
  /// Waits up to `timeout` of wall time for the first clock message.
  bool wait_for_clock(std::chrono::milliseconds timeout) const;

 private:
  std::atomic<Nanos::rep> now_{0};
  std::atomic<std::uint64_t> ticks_{0};
  std::unique_ptr<Subscriber<rosgraph_msgs::msg::Clock>> sub_;
};

}  // namespace tiago::dds
