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
/// keep-alive repeats the last one meanwhile (and during an on_tick that
/// takes long, a choice of the tree say) so the simulator does not drop
/// a participant that is merely busy.

#include "common/clock.hpp"
#include "common/dds/node.hpp"
#include "common/dds/types.hpp"

#include <condition_variable>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace tiago::dds {

/// It is also the service's clock: now() is the newest simulation time.
class LockstepParticipant final : public Clock {
 public:
  /// `on_tick(t)` runs on the DDS thread for each new time, before the
  /// acknowledgement. With `enabled` false nothing is acknowledged (the
  /// service runs free, as against a real robot or a realtime simulator)
  /// but `on_tick` still runs.
  ///
  /// The participant joins the lockstep (acknowledges its first tick) only
  /// once `ready` says the service's connections are up (its topics
  /// matched), or after `max_wait` of wall time with a warning: a request
  /// that waits for discovery at some tick or other would make a run
  /// unrepeatable. `ready` may run before the service's constructor ends.
  LockstepParticipant(Node& node, std::string name, std::function<void(Nanos)> on_tick, bool enabled = true,
                      std::function<bool()> ready = {}, std::chrono::milliseconds max_wait = std::chrono::seconds(10));
  /// Tells the simulator to stop waiting for this participant.
  ~LockstepParticipant() override;
  LockstepParticipant(const LockstepParticipant&) = delete;
  LockstepParticipant& operator=(const LockstepParticipant&) = delete;

  /// No more ticks from now on (the service is going; the participant
  /// still answers for its holds until it is destroyed).
  void stop();

  /// From now until release(), ticks are not acknowledged.
  void hold();
  /// The same, but released by itself after `max` of wall time (with a
  /// warning: the run may not repeat), for a hold that waits on a peer that
  /// may be gone. Returns the token to release it with.
  std::uint64_t hold_for(std::chrono::milliseconds max, std::string what);
  /// Releases a hold_for() hold, unless it has expired already.
  void release(std::uint64_t token);
  /// Acknowledges the newest tick seen while held.
  void release();

  /// The newest time seen on the clock (0 before the first).
  Nanos now() const override;
  const std::string& name() const { return name_; }

 private:
  void on_clock(const rosgraph_msgs::msg::Clock& c);
  /// A tick, from the clock topic or from the keep-alive; under clock_mutex_.
  void on_time(Nanos t);
  void ack_locked(Nanos t, bool leaving = false);
  void release_locked();
  void keep_alive();

  std::string name_;
  std::function<void(Nanos)> on_tick_;
  bool enabled_;
  std::function<bool()> ready_;
  std::chrono::steady_clock::time_point ready_deadline_{};
  bool joined_{false};
  bool in_tick_{false};  ///< on_tick is running: a release must not acknowledge yet
  std::mutex clock_mutex_;  ///< one tick at a time, taken before mutex_
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  /// A tick refused because the service was not ready: the simulator may
  /// be holding it, for a service started again gets only that one.
  std::optional<Nanos> refused_;
  Nanos latest_{-1};
  Nanos acked_{-1};
  int ack_readers_{0};  ///< readers of clock_ack matched when the last acknowledgement went
  int holds_{0};
  struct TimedHold {
    std::uint64_t token;
    std::chrono::steady_clock::time_point until;
    std::string what;
  };
  std::vector<TimedHold> timed_;  ///< holds the keep-alive releases when they expire
  std::uint64_t next_token_{1};
  bool stopping_{false};
  std::chrono::steady_clock::time_point last_keep_alive_{};
  std::unique_ptr<Publisher<tiago_msgs::msg::ClockAck>> ack_pub_;
  std::unique_ptr<Subscriber<rosgraph_msgs::msg::Clock>> clock_sub_;
  std::thread keep_alive_;
};

}  // namespace tiago::dds
