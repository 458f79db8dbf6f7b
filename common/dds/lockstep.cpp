#include "common/dds/lockstep.hpp"

#include "common/dds/sim_clock.hpp"
#include "common/logging.hpp"

#include <algorithm>

namespace tiago::dds {

LockstepParticipant::LockstepParticipant(Node& node, std::string name, std::function<void(Nanos)> on_tick,
                                         bool enabled, std::function<bool()> ready, std::chrono::milliseconds max_wait)
    : name_(std::move(name)),
      on_tick_(std::move(on_tick)),
      enabled_(enabled),
      ready_(std::move(ready)),
      ready_deadline_(std::chrono::steady_clock::now() + max_wait) {
  ack_pub_ = node.publisher<tiago_msgs::msg::ClockAck>("clock_ack", Qos::reliable(50));
  clock_sub_ = node.subscribe<rosgraph_msgs::msg::Clock>(
      "clock", Qos::latched(), [this](const rosgraph_msgs::msg::Clock& c) { on_clock(c); });
  if (enabled_) keep_alive_ = std::thread([this] { keep_alive(); });
}

LockstepParticipant::~LockstepParticipant() {
  clock_sub_.reset();  // no more ticks
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    if (enabled_) ack_locked(latest_, true);
  }
  cv_.notify_all();
  if (keep_alive_.joinable()) keep_alive_.join();
  // The leave must reach the simulator before the writer goes with this
  // object: a writer deleted at once may drop it, and the simulator then
  // drops the participant 2 s later instead, its time going on meanwhile
  // (a run's end tick, with --stop-on-leave, would depend on the machine).
  if (enabled_ && !ack_pub_->wait_for_acknowledgments(std::chrono::seconds(1)))
    log::warn("{}: the simulator did not confirm that it left", name_);
}

void LockstepParticipant::stop() { clock_sub_.reset(); }

void LockstepParticipant::on_clock(const rosgraph_msgs::msg::Clock& c) {
  std::lock_guard serial(clock_mutex_);
  on_time(from_msg(c.clock()));
}

void LockstepParticipant::on_time(Nanos t) {
  {
    std::lock_guard lock(mutex_);
    if (!joined_ && enabled_ && ready_) {
      if (!ready_()) {
        if (std::chrono::steady_clock::now() < ready_deadline_) {
          refused_ = t;
          return;
        }
        log::warn("{}: joining lockstep before all its topics matched: this run may not repeat", name_);
      }
      joined_ = true;
      refused_.reset();
    }
    // The simulator repeats time 0 while it waits for its participants.
    if (t == latest_ && t == acked_) {
      ack_locked(t);
      return;
    }
    latest_ = t;
    in_tick_ = true;
  }
  if (on_tick_) on_tick_(t);
  std::lock_guard lock(mutex_);
  in_tick_ = false;
  if (enabled_ && holds_ == 0) ack_locked(t);
}

void LockstepParticipant::hold() {
  std::lock_guard lock(mutex_);
  ++holds_;
}

std::uint64_t LockstepParticipant::hold_for(std::chrono::milliseconds max, std::string what) {
  std::lock_guard lock(mutex_);
  ++holds_;
  timed_.push_back({next_token_, std::chrono::steady_clock::now() + max, std::move(what)});
  return next_token_++;
}

void LockstepParticipant::release(std::uint64_t token) {
  std::lock_guard lock(mutex_);
  const auto it = std::find_if(timed_.begin(), timed_.end(), [&](const TimedHold& h) { return h.token == token; });
  if (it == timed_.end()) return;
  timed_.erase(it);
  release_locked();
}

void LockstepParticipant::release() {
  std::lock_guard lock(mutex_);
  release_locked();
}

void LockstepParticipant::release_locked() {
  // During on_tick the tick is acknowledged when on_tick ends, after the
  // commands it sends.
  if (holds_ > 0 && --holds_ == 0 && enabled_ && !in_tick_ && latest_ > acked_) ack_locked(latest_);
}

Nanos LockstepParticipant::now() const {
  std::lock_guard lock(mutex_);
  return latest_ < Nanos{0} ? Nanos{0} : latest_;
}

void LockstepParticipant::ack_locked(Nanos t, bool leaving) {
  if (t < Nanos{0} && !leaving) return;
  tiago_msgs::msg::ClockAck a;
  a.participant(name_);
  a.stamp(to_msg(std::max(t, Nanos{0})));
  a.leaving(leaving);
  // The simulator's acknowledgement callback takes no lock of ours, so
  // publishing under the mutex cannot deadlock even in one process.
  ack_pub_->publish(a);
  ack_readers_ = ack_pub_->matched();
  if (!leaving) acked_ = std::max(acked_, t);
}

void LockstepParticipant::keep_alive() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    cv_.wait_for(lock, std::chrono::milliseconds(100));
    if (stopping_) break;
    const auto now = std::chrono::steady_clock::now();
    for (auto it = timed_.begin(); it != timed_.end();) {
      if (it->until > now) {
        ++it;
        continue;
      }
      log::warn("{}: gave up waiting for {}: this run may not repeat", name_, it->what);
      it = timed_.erase(it);
      release_locked();
    }
    // The service got ready after it refused a tick: take that tick up,
    // unless a newer one came meanwhile.
    if (refused_ && !joined_ && (ready_() || now >= ready_deadline_)) {
      const Nanos t = *refused_;
      lock.unlock();
      {
        std::lock_guard serial(clock_mutex_);
        bool still = false;
        {
          std::lock_guard check(mutex_);
          still = !stopping_ && !joined_ && refused_ == t;
        }
        if (still) on_time(t);
      }
      lock.lock();
      continue;
    }
    // An acknowledgement sent before the simulator's reader matched never
    // reached it (a reliable volatile writer keeps nothing for a reader
    // that comes later): a participant started while the simulator held
    // its tick answered that latched tick at once. Sent again once a
    // reader more has matched; a repeat moves no time.
    const bool reader_came = ack_pub_->matched() > ack_readers_;
    // Busy (held, or a long on_tick), not gone: repeat the last
    // acknowledgement, which moves no time.
    const bool busy = (holds_ > 0 || in_tick_) && now - last_keep_alive_ > std::chrono::milliseconds(500);
    if (acked_ >= Nanos{0} && (reader_came || busy)) {
      ack_locked(acked_);
      last_keep_alive_ = now;
    }
  }
}

}  // namespace tiago::dds
