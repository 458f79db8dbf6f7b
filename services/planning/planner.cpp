#include "services/planning/planner.hpp"

#include "services/planning/ompl_planner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace tiago::planning {

const char* to_string(PlanError e) {
  switch (e) {
    case PlanError::kOk: return "ok";
    case PlanError::kNoMap: return "no map yet";
    case PlanError::kStartOccupied: return "start occupied";
    case PlanError::kGoalOccupied: return "goal occupied";
    case PlanError::kGoalUnknown: return "goal unknown";
    case PlanError::kNoPath: return "no path";
    case PlanError::kTimeout: return "timeout";
    case PlanError::kInvalid: return "invalid request";
  }
  return "?";
}

std::optional<grid::Cell> nearest_free(const grid::OccupancyGrid& cs, const Traversability& trav, grid::Cell from,
                                       double radius) {
  if (trav.free(cs, from)) return from;
  // No further than the grid reaches, whatever the radius asked.
  const double cells = std::min(radius / cs.info.resolution, static_cast<double>(std::max(cs.info.width, cs.info.height)));
  if (!(cells >= 0)) return std::nullopt;
  const int r = static_cast<int>(std::ceil(cells));
  std::optional<grid::Cell> best;
  long best_d2 = static_cast<long>(r) * r + 1;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const long d2 = static_cast<long>(dx) * dx + static_cast<long>(dy) * dy;
      const grid::Cell c{from.x + dx, from.y + dy};
      if (d2 < best_d2 && trav.free(cs, c)) {
        best_d2 = d2;
        best = c;
      }
    }
  return best;
}

namespace {

AStarConfig through_unknown(AStarConfig c) {
  c.traversability.unknown_blocks = false;
  return c;
}

}  // namespace

Planner::Planner(PlannerConfig config)
    : config_(config), astar_(config.astar), astar_unknown_(through_unknown(config.astar)) {}

PlanOutcome Planner::plan(const grid::OccupancyGrid& cs, const PlanRequest& req) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanOutcome out;
  auto fail = [&](PlanError e, std::string why) {
    out.error = e;
    out.message = std::move(why);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  if (cs.data.empty()) return fail(PlanError::kNoMap, "no configuration space received yet");
  if (!req.start.allFinite() || !req.goal.allFinite()) return fail(PlanError::kInvalid, "start or goal is not finite");
  const bool is_ompl =
      std::find(ompl_planner_names().begin(), ompl_planner_names().end(), req.planner) != ompl_planner_names().end();
  if (req.planner != "astar" && !is_ompl)
    return fail(PlanError::kInvalid, fmt::format("unknown planner '{}' (astar, rrtconnect, rrtstar, prmstar, bitstar)",
                                                 req.planner));
  const auto& info = cs.info;
  AStar& astar = req.through_unknown ? astar_unknown_ : astar_;
  const auto& trav = astar.config().traversability;
  const grid::Cell sc = info.cell_of(req.start), gc = info.cell_of(req.goal);
  if (!info.contains(sc)) return fail(PlanError::kInvalid, fmt::format("start ({:.2f}, {:.2f}) is outside the map",
                                                                       req.start.x(), req.start.y()));
  if (!info.contains(gc)) return fail(PlanError::kInvalid, fmt::format("goal ({:.2f}, {:.2f}) is outside the map",
                                                                      req.goal.x(), req.goal.y()));
  const auto s = nearest_free(cs, trav, sc, config_.start_search_radius);
  if (!s) return fail(PlanError::kStartOccupied,
                      fmt::format("no free cell within {} m of the start", config_.start_search_radius));
  if (req.goal_tolerance && !(*req.goal_tolerance >= 0 && *req.goal_tolerance <= 10))
    return fail(PlanError::kInvalid, fmt::format("goal tolerance {} m is not in [0, 10]", *req.goal_tolerance));
  const double tolerance = req.goal_tolerance.value_or(config_.goal_tolerance);
  // A goal is where the robot stops and maybe turns: outside the pass-only
  // band if it can be, within the tolerance.
  Traversability settle = trav;
  settle.blocked_from = std::min(trav.blocked_from, int{grid::kPassOnly});
  auto g = nearest_free(cs, settle, gc, tolerance);
  if (!g) g = nearest_free(cs, trav, gc, tolerance);
  if (!g && cs[gc] < 0)
    return fail(PlanError::kGoalUnknown, fmt::format("the goal ({:.2f}, {:.2f}) is in floor not seen yet, and no free "
                                                     "cell within {} m of it is known",
                                                     req.goal.x(), req.goal.y(), tolerance));
  if (!g)
    return fail(PlanError::kGoalOccupied, fmt::format("no free cell within {} m of the goal ({:.2f}, {:.2f})",
                                                      tolerance, req.goal.x(), req.goal.y()));
  const Eigen::Vector2d start = *s == sc ? req.start : info.centre(*s);
  out.goal = *g == gc ? req.goal : info.centre(*g);

  if (req.planner == "astar") {
    const auto found = astar.search(cs, *s, *g);
    if (!found) return fail(PlanError::kNoPath, "A*: no path");
    out.expanded = found->expanded;
    out.path = shorten(cs, trav, found->cells, start, out.goal);
    // Pull corners taut, but never into dearer cells than A* chose to cross.
    int worst = 0;
    for (const auto& c : found->cells) worst = std::max<int>(worst, cs[c]);
    pull_taut(cs, trav, out.path, config_.astar.cost_weight > 0 ? worst : 100, config_.taut_passes);
  } else {
    const double limit = req.time_limit > 0 ? req.time_limit : config_.default_time_limit;
    const auto r = plan_with_ompl(cs, trav, req.planner, start, out.goal, limit);
    if (!r.solved) return fail(PlanError::kTimeout, fmt::format("{}: no solution in {} s", req.planner, limit));
    out.path = r.path;
  }
  if (start != req.start) out.path.insert(out.path.begin(), req.start);
  out.length = length(out.path);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tiago::planning
