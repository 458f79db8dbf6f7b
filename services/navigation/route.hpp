#pragma once
/// @file
/// A route: steps for the navigation service, driven one after the other
/// (the mapping phase's exploration waypoints, for one). Each step is a
/// goal to plan to and reach, optionally with a final heading, or a turn in
/// place. tiago_route drives one from a file; the mission's tree will drive
/// the same files.

#include "common/dds/action.hpp"
#include "common/dds/lockstep.hpp"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace tiago::navigation {

struct RouteStep {
  std::vector<double> to;  ///< [x, y] or [x, y, yaw] (m, m, rad): plan to it and drive there
  double turn{NAN};        ///< or: turn in place to this heading (rad)

  template <class V> void visit(V& v) {
    v("to", to);
    v("turn", turn);
  }
};

struct RouteFile {
  double start_after{1.5};    ///< s of simulation time to wait first (for the first map)
  int retries{2};             ///< attempts more per step after a failure
  double retry_after{1.0};    ///< s of simulation time between attempts
  double step_timeout{120};   ///< s of simulation time per step
  std::vector<RouteStep> steps;

  template <class V> void visit(V& v);
};

/// @throws tiago::config::ConfigError naming the file and the step that is
/// neither a goal of 2 or 3 numbers nor a turn.
RouteFile load_route(const std::string& path);

/// Drives a route through `navigate`, one step per goal, from the ticks of
/// the simulator's clock.
class RouteRunner {
 public:
  RouteRunner(dds::Node& node, RouteFile route, bool lockstep = true);
  ~RouteRunner();

  /// Until the route is done or failed: true if every step succeeded.
  /// From then on the runner holds the simulator's time.
  bool wait();
  /// Why it failed, if it did.
  std::string failure() const;

 private:
  void on_tick(Nanos t);
  void finish_locked();

  RouteFile route_;
  std::atomic<bool> ready_{false};
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::size_t step_{0};
  int attempt_{0};
  std::optional<std::uint64_t> seq_;
  Nanos next_try_{0};
  bool done_{false};
  std::string failure_;
  std::unique_ptr<dds::LockstepParticipant> lockstep_;
  std::unique_ptr<dds::NavigateClient> client_;
};

}  // namespace tiago::navigation
