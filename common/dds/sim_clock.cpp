#include "common/dds/sim_clock.hpp"

#include <thread>

namespace tiago::dds {

builtin_interfaces::msg::Time to_msg(Nanos t) {
  builtin_interfaces::msg::Time m;
  auto ns = t.count();
  auto sec = ns / 1'000'000'000;
  auto rem = ns % 1'000'000'000;
  if (rem < 0) {
    rem += 1'000'000'000;
    --sec;
  }
  m.sec(static_cast<int32_t>(sec));
  m.nanosec(static_cast<uint32_t>(rem));
  return m;
}

Nanos from_msg(const builtin_interfaces::msg::Time& t) {
  return Nanos{static_cast<int64_t>(t.sec()) * 1'000'000'000 + t.nanosec()};
}

SimClock::SimClock(Node& node)
    : sub_(node.subscribe<rosgraph_msgs::msg::Clock>("clock", Qos::latched(), [this](const rosgraph_msgs::msg::Clock& c) {
        const auto t = from_msg(c.clock()).count();
        // Never go backwards, even if an old sample arrives late.
        auto cur = now_.load();
        while (t > cur && !now_.compare_exchange_weak(cur, t)) {}
        ++ticks_;
      })) {}

bool SimClock::wait_for_clock(std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (ticks_.load() == 0) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace tiago::dds
