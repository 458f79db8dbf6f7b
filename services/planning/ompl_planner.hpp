#pragma once
/// @file
/// OMPL's sampling-based planners (Kavraki's group, Sucan, Moll and Kavraki,
/// "The Open Motion Planning Library", 2012) on the same configuration space
/// and with the same validity test as A*, for comparison: a state is valid
/// where its cell is traversable and a motion is valid where
/// `Traversability::segment_free` accepts it. Knows nothing of DDS.

#include "services/planning/path_shortening.hpp"

#include <optional>
#include <string>
#include <vector>

namespace tiago::planning {

/// The planners one can ask for by name.
const std::vector<std::string>& ompl_planner_names();  // rrtconnect, rrtstar, prmstar, bitstar

struct OmplResult {
  bool solved{false};     ///< an exact solution (approximate ones do not count)
  Waypoints path;         ///< after OMPL's own simplification
  double seconds{0};      ///< wall time in solve + simplify
};

/// Plans from `start` to `goal` (world, m) within `time_limit` seconds with
/// the named planner. Optimising planners (RRT*, PRM*, BIT*) use all of it.
/// Start and goal must be valid.
/// @throws std::invalid_argument for an unknown planner name.
OmplResult plan_with_ompl(const grid::OccupancyGrid& cspace, const Traversability& trav, const std::string& planner,
                          const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double time_limit);

/// Seeds OMPL's random generators and quiets its logging to warnings. Call
/// it before the first plan; only the first call in a process counts.
void init_ompl(std::uint32_t seed);

}  // namespace tiago::planning
