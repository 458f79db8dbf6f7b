#pragma once
/// @file
/// The newest few messages of a topic, ordered by their header's stamp, to
/// read the one a run had at a given simulation time.
///
/// In lockstep, which message has arrived by tick t is up to DDS's threads:
/// a map published at t - 0.01 s is there in one run and not yet in the
/// next, and a choice made on it differs. A message stamped well before t
/// (`kSettled`, tens of lockstep round trips) has arrived in every run, so
/// code whose decisions must repeat reads `as_of(t - kSettled)`.

#include "common/clock.hpp"
#include "common/dds/sim_clock.hpp"
#include "common/logging.hpp"

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace tiago::dds {

/// How long before a tick a latched topic's message must be stamped to have
/// arrived in every lockstep run: 50 control periods of 10 ms.
inline constexpr Nanos kSettled = std::chrono::milliseconds(500);

template <class T> class StampedHistory {
 public:
  /// Keeps the `depth` newest stamps; it must cover kSettled plus one
  /// publication period of the topic.
  explicit StampedHistory(std::size_t depth) : depth_(depth) {
    if (depth == 0) throw std::invalid_argument("StampedHistory: depth must be at least 1");
  }

  /// Adds `m`; a message with a stamp already held replaces it.
  void add(const T& m) {
    const Nanos t = from_msg(m.header().stamp());
    auto it = std::lower_bound(kept_.begin(), kept_.end(), t, [](const auto& e, Nanos s) { return e.first < s; });
    if (it != kept_.end() && it->first == t) {
      it->second = m;
      return;
    }
    kept_.insert(it, {t, m});
    if (kept_.size() > depth_) kept_.pop_front();
  }

  /// The newest message stamped at or before `t`, or nullptr if none is
  /// kept (none arrived yet, or all are newer).
  const T* as_of(Nanos t) const {
    auto it = std::upper_bound(kept_.begin(), kept_.end(), t, [](Nanos s, const auto& e) { return s < e.first; });
    return it == kept_.begin() ? nullptr : &std::prev(it)->second;
  }

  /// The newest message, whatever its stamp.
  const T* newest() const { return kept_.empty() ? nullptr : &kept_.back().second; }
  std::size_t size() const { return kept_.size(); }
  /// Whether `t` is older than every stamp kept although the depth is
  /// full: the depth does not span back to it, and as_of(t) will never
  /// give anything (the tree's 8 stamps of gripper/state, 100 a second,
  /// spanned 0.07 s of kSettled's 0.5 s).
  bool too_shallow_for(Nanos t) const { return kept_.size() >= depth_ && kept_.front().first > t; }
  /// The span of the stamps kept, newest minus oldest.
  Nanos span() const { return kept_.empty() ? Nanos{0} : kept_.back().first - kept_.front().first; }

 private:
  std::size_t depth_;
  std::deque<std::pair<Nanos, T>> kept_;
};

/// A subscription that keeps a StampedHistory of its topic, for code that
/// polls from a lockstep tick.
template <class T> class History {
 public:
  History(Node& node, const std::string& topic, const Qos& qos, std::size_t depth)
      : topic_(topic), depth_(depth), kept_(depth), sub_(node.subscribe<T>(topic, qos, [this](const T& m) {
          std::lock_guard lock(mutex_);
          kept_.add(m);
        })) {}

  /// The newest message stamped at or before `t`, if one is kept. Says
  /// once, as an error, when the depth is too shallow to ever reach `t`.
  std::optional<T> as_of(Nanos t) const {
    std::lock_guard lock(mutex_);
    const T* m = kept_.as_of(t);
    if (!m && !said_too_shallow_ && kept_.too_shallow_for(t)) {
      said_too_shallow_ = true;
      log::error("{}: its {} kept messages span {:.3f} s and never reach back to t = {:.3f} s, so it reads as if "
                 "none came: its depth must cover kSettled ({:.1f} s) and a period",
                 topic_, depth_, to_seconds(kept_.span()), to_seconds(t), to_seconds(kSettled));
    }
    return m ? std::optional<T>(*m) : std::nullopt;
  }
  /// What every lockstep run had at tick `t`: as_of(t - kSettled).
  std::optional<T> settled(Nanos t) const { return as_of(t - kSettled); }
  const Subscriber<T>& subscriber() const { return *sub_; }

 private:
  std::string topic_;
  std::size_t depth_;
  mutable std::mutex mutex_;
  mutable bool said_too_shallow_{false};
  StampedHistory<T> kept_;
  std::unique_ptr<Subscriber<T>> sub_;  // last: it may add as soon as it exists
};

}  // namespace tiago::dds
