#pragma once
/// @file
/// Time as services see it. Control and timeouts use a Clock: in the
/// running stack that is simulation time from the `clock` topic
/// (tiago::dds::SimClock); in tests a ManualClock; for tools SteadyClock.

#include <atomic>
#include <chrono>

namespace tiago {

/// Nanoseconds since the clock's epoch (the simulation's start for SimClock).
using Nanos = std::chrono::nanoseconds;

/// Seconds as a double, for logs and messages.
inline double to_seconds(Nanos t) { return std::chrono::duration<double>(t).count(); }
inline Nanos from_seconds(double s) { return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s)); }

class Clock {
 public:
  virtual ~Clock() = default;
  /// The current time; never decreases.
  virtual Nanos now() const = 0;
};

/// Wall-clock time since the process started (std::chrono::steady_clock).
class SteadyClock final : public Clock {
 public:
  SteadyClock() : start_(std::chrono::steady_clock::now()) {}
  Nanos now() const override {
    return std::chrono::duration_cast<Nanos>(std::chrono::steady_clock::now() - start_);
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// A clock that moves only when told: for tests.
class ManualClock final : public Clock {
 public:
  explicit ManualClock(Nanos start = Nanos{0}) : now_(start.count()) {}
  Nanos now() const override { return Nanos{now_.load()}; }
  void advance(Nanos dt) { now_ += dt.count(); }

 private:
  std::atomic<Nanos::rep> now_;
};

}  // namespace tiago
