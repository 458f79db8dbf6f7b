#pragma once
/// @file
/// A service's part in the simulator's lockstep (DESIGN.md, "the clock
/// contract"): it acknowledges each clock tick once it has dealt with it, so
/// time only moves on when every synchronous participant is ready, and runs
/// repeat exactly. Samples a tick's sensors carry reach a participant before
/// the tick's clock (the simulator publishes the clock last, and one
/// participant's samples arrive in order), so the acknowledgement of time t
/// says "I have seen everything of time t".
///
/// Work that must happen "between two ticks" (a plan, a map update) holds
/// the participant: acknowledgements wait until it is released, and a
/// keep-alive repeats the last one meanwhile so the simulator does not drop
/// a participant that is merely busy.

#include "common/clock.hpp"
#include "common/dds/node.hpp"
#include "common/dds/types.hpp"

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace tiago::dds {

class LockstepParticipant {
 public:
  /// `on_tick(t)` runs on the DDS thread for each new time, before the
  /// acknowledgement. With `enabled` false nothing is acknowledged (the
  /// service runs free, as against a real robot or a realtime simulator)
  /// but `on_tick` still runs.
  LockstepParticipant(Node& node, std::string name, std::function<void(Nanos)> on_tick, bool enabled = true);
  /// Tells the simulator to stop waiting for this participant.
  ~LockstepParticipant();
  LockstepParticipant(const LockstepParticipant&) = delete;
  LockstepParticipant& operator=(const LockstepParticipant&) = delete;

  /// From now until release(), ticks are not acknowledged.
  void hold();
  /// Acknowledges the newest tick seen while held.
  void release();

  /// The newest time seen on the clock.
  Nanos now() const;
  const std::string& name() const { return name_; }

 private:
  void on_clock(const rosgraph_msgs::msg::Clock& c);
  void ack_locked(Nanos t, bool leaving = false);
  void keep_alive();

  std::string name_;
  std::function<void(Nanos)> on_tick_;
  bool enabled_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  Nanos latest_{-1};
  Nanos acked_{-1};
  int holds_{0};
  bool stopping_{false};
  std::unique_ptr<Publisher<tiago_msgs::msg::ClockAck>> ack_pub_;
  std::unique_ptr<Subscriber<rosgraph_msgs::msg::Clock>> clock_sub_;
  std::thread keep_alive_;
};

}  // namespace tiago::dds
