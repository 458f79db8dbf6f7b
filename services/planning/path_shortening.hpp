#pragma once
/// @file
/// Turning a grid path into world waypoints: line-of-sight shortening, then
/// pulling the remaining corners taut. Both only accept a straight segment
/// that `Traversability::segment_free` accepts and that is no dearer (in
/// cspace cost) than the stretch of path it replaces, so a shortened path
/// never runs closer to a wall than the path it came from. Knows nothing of
/// DDS.

#include "services/planning/traversability.hpp"

#include <Eigen/Core>

#include <vector>

namespace tiago::planning {

using Waypoints = std::vector<Eigen::Vector2d>;

/// Greedy line-of-sight shortening of a cell path (each cell the neighbour
/// of the last): from each kept cell, the furthest later cell it sees
/// directly becomes the next waypoint. The first and last points are
/// `start` and `goal` (world), which lie in the first and last cells.
Waypoints shorten(const grid::OccupancyGrid& cspace, const Traversability& trav,
                  const std::vector<grid::Cell>& cells, const Eigen::Vector2d& start, const Eigen::Vector2d& goal);

/// Pulls the path taut like an elastic band: adds a vertex every four
/// cells, slides each towards the midpoint of its neighbours as far as
/// both its segments stay free (up to `passes` sweeps, fewer once a sweep
/// gains under 0.1 mm), then drops the vertices whose neighbours see each
/// other. Every segment of the result is free; it is never longer.
void pull_taut(const grid::OccupancyGrid& cspace, const Traversability& trav, Waypoints& path, int max_cost = 100,
               int passes = 30);

/// Sum of segment lengths, m.
double length(const Waypoints& path);

}  // namespace tiago::planning
