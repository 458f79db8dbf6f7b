#pragma once
/// @file
/// A plan request from start to goal on the configuration space, answered
/// by A* or an OMPL planner, with the outcomes a caller must tell apart.
/// Knows nothing of DDS.

#include "services/planning/astar.hpp"
#include "services/planning/path_shortening.hpp"

#include <optional>
#include <string>

namespace tiago::planning {

enum class PlanError {
  kOk,
  kNoMap,
  kStartOccupied,  ///< no traversable cell near the start
  kGoalOccupied,   ///< no traversable cell within the goal tolerance, and the goal cell is seen
  kGoalUnknown,    ///< no traversable cell within the goal tolerance, and the goal cell is unseen
  kNoPath,
  kTimeout,
  kInvalid,        ///< not a number, outside the map, unknown planner
};

const char* to_string(PlanError e);

struct PlanRequest {
  Eigen::Vector2d start{0, 0};  ///< m, world
  Eigen::Vector2d goal{0, 0};   ///< m, world
  std::string planner{"astar"};  ///< "astar" or one of ompl_planner_names()
  double time_limit{0};         ///< s; 0: the configured default
  std::optional<double> goal_tolerance{};  ///< m an occupied goal may move, in [0, 10]; none: the configured one
  bool through_unknown{false};  ///< unseen cells are traversable (exploration), whatever the configuration says
};

struct PlannerConfig {
  AStarConfig astar;
  double start_search_radius{0.5};  ///< m: how far from an occupied start a free cell is sought
  double goal_tolerance{0.3};       ///< m
  double default_time_limit{1.0};   ///< s, for OMPL planners
  int taut_passes{30};              ///< elastic-band sweeps after line-of-sight shortening
};

struct PlanOutcome {
  PlanError error{PlanError::kOk};
  std::string message;
  Waypoints path;         ///< world, start to goal (the requested start first)
  double length{0};       ///< m
  double seconds{0};      ///< wall time spent
  Eigen::Vector2d goal{0, 0};  ///< where the path ends: the goal, or the free cell that replaced it
  std::size_t expanded{0};     ///< A*: cells expanded
};

/// The nearest traversable cell to `from` within `radius` (m), by distance
/// between centres; `from` itself if it is traversable.
std::optional<grid::Cell> nearest_free(const grid::OccupancyGrid& cspace, const Traversability& trav,
                                       grid::Cell from, double radius);

class Planner {
 public:
  explicit Planner(PlannerConfig config = {});

  /// Plans on `cspace`. An occupied start plans from the nearest free cell
  /// (the path still begins at the requested start); an occupied goal is
  /// moved to the nearest free cell within the tolerance.
  PlanOutcome plan(const grid::OccupancyGrid& cspace, const PlanRequest& request);

  const PlannerConfig& config() const { return config_; }

 private:
  PlannerConfig config_;
  AStar astar_;
  AStar astar_unknown_;  ///< the same with unseen cells traversable
};

}  // namespace tiago::planning
