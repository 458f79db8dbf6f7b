#pragma once
/// @file
/// tiago_planning's DDS adapter: keeps the newest configuration space from
/// `cspace` and answers `plan` requests with a Planner, publishing each
/// path found on `path` too. A plan is worked out between two ticks of the
/// simulator's lockstep (the participant is held meanwhile), so it takes
/// no simulation time and a run repeats exactly.

#include "common/dds/action.hpp"
#include "common/dds/lockstep.hpp"
#include "common/dds/node.hpp"
#include "services/planning/planner.hpp"

#include <condition_variable>
#include <deque>
#include <set>
#include <mutex>
#include <thread>

namespace tiago::planning {

struct PlanningConfig {
  double cost_weight{2.0};          ///< A*: extra cost per metre at cspace value 99
  bool unknown_blocks{true};        ///< unknown cells are not traversable
  double start_search_radius{0.5};  ///< m
  double goal_tolerance{0.3};       ///< m, when a request gives none (0)
  double default_time_limit{1.0};   ///< s, OMPL planners
  double max_time_limit{10.0};      ///< s: longer requests are refused
  unsigned seed{1};                 ///< OMPL's random generators
  bool lockstep{true};

  template <class V> void visit(V& v);
  PlannerConfig planner() const;
};

PlanningConfig load_planning_config(const std::string& path);

class PlanningNode {
 public:
  PlanningNode(dds::Node& node, const PlanningConfig& config);
  ~PlanningNode();

  std::uint64_t plans_served() const;

 private:
  void on_goal(const tiago_msgs::msg::PlanGoal& g);
  void work();
  tiago_msgs::msg::PlanResult answer(const tiago_msgs::msg::PlanGoal& g);

  PlanningConfig config_;
  Planner planner_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<tiago_msgs::msg::PlanGoal> queue_;
  std::set<std::string> cancelled_;
  /// The two newest configuration spaces and their stamps (newest last): a
  /// request is planned on the newest one made before the request's tick,
  /// since the one of its own tick may or may not be here yet.
  std::deque<std::pair<Nanos, grid::OccupancyGrid>> cspaces_;
  std::uint64_t served_{0};
  bool stopping_{false};
  std::unique_ptr<dds::Publisher<nav_msgs::msg::Path>> path_pub_;
  std::unique_ptr<dds::Subscriber<nav_msgs::msg::OccupancyGrid>> cspace_sub_;
  std::unique_ptr<dds::LockstepParticipant> lockstep_;
  std::unique_ptr<dds::PlanServer> server_;
  std::thread worker_;
};

}  // namespace tiago::planning
