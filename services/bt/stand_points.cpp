#include "services/bt/stand_points.hpp"

#include "common/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace tiago::bt {

namespace {

/// The cspace value at a world point; 100 outside the grid, -1 unseen.
int cspace_at(const grid::OccupancyGrid& cs, const Eigen::Vector2d& p) {
  const auto c = cs.info.cell_of(p);
  return cs.info.contains(c) ? cs[c] : 100;
}

bool standable(const grid::OccupancyGrid& cs, const Eigen::Vector2d& p, int max_cspace) {
  const int v = cspace_at(cs, p);
  return v >= 0 && v <= max_cspace;
}

/// How far behind `p` along `heading` the robot can start driving straight
/// to it: the first point, a cell at a time up to config.approach, where
/// the configuration space lets the robot turn (approach_cspace), with the
/// footprint clear all the way.
std::optional<double> approach_from(const grid::OccupancyGrid& cs, const Eigen::Vector2d& p,
                                    const Eigen::Vector2d& heading, const StandConfig& config,
                                    const FootprintCheck& footprint) {
  const double step = cs.info.resolution;
  for (double s = 0; s <= config.approach + 1e-9; s += step) {
    const Eigen::Vector2d q = p - s * heading;
    if (!footprint(q)) return std::nullopt;
    if (s > 0 && standable(cs, q, config.approach_cspace)) return s;
  }
  return std::nullopt;
}

}  // namespace

StandChoice choose_stand(const grid::OccupancyGrid& cs, const grid::Grid<float>& walk, const Eigen::Vector2d& target,
                         const StandConfig& config, const ReachCheck& reach, const FootprintCheck& footprint) {
  StandChoice out;
  std::vector<Stand> candidates;
  std::vector<int> sector_of;  ///< per candidate
  // The pose at distance d from the target in direction a (rad), facing
  // it less `offset`: a candidate if the robot can walk there; false when
  // it cannot stand there at all.
  const auto consider = [&](double d, double a, double offset, int sector) -> bool {
    const Eigen::Vector2d p = target + d * Eigen::Vector2d(std::cos(a), std::sin(a));
    const double facing = std::atan2(target.y() - p.y(), target.x() - p.x());
    const double yaw = std::remainder(facing + offset, 2 * M_PI);
    const Eigen::Vector2d heading(std::cos(yaw), std::sin(yaw));
    if (!standable(cs, p - config.back_off * heading, config.max_cspace)) return false;
    double closer = 0;
    if (!standable(cs, p, config.max_cspace)) {
      const auto s = footprint ? approach_from(cs, p, heading, config, footprint) : std::nullopt;
      if (!s) return false;
      closer = *s;
    }
    ++out.free;
    const Eigen::Vector2d from = p - closer * heading;
    const float w = walk.info == cs.info ? walk[cs.info.cell_of(from)] : INFINITY;
    if (!std::isfinite(w)) return true;
    ++out.reachable;
    Stand s;
    s.pose = {p.x(), p.y(), yaw};
    s.approach = {from.x(), from.y(), yaw};
    s.closer = closer;
    s.walk = w + closer;
    s.cost = s.walk + config.cspace_weight * std::min(99, cspace_at(cs, p)) / 99.0 +
             config.reach_weight * std::max(0.0, d - config.comfortable);
    candidates.push_back(s);
    sector_of.push_back(sector);
    return true;
  };
  const int rings = static_cast<int>(std::floor((config.max_distance - config.min_distance) / config.distance_step + 1e-9)) + 1;
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < config.directions; ++k)
      for (double offset : config.yaw_offsets) {
        ++out.candidates;
        consider(config.min_distance + r * config.distance_step, 2 * M_PI * k / config.directions, offset,
                 k * std::max(1, config.sectors) / config.directions);
      }
  // The nearest pose the robot fits in, in each of finer directions: a
  // target at the arm's reach in a corner between two counters has free
  // floor within reach only in a sliver that the rings cross at most once.
  for (int k = 0; k < config.nearest_directions; ++k)
    for (double offset : config.yaw_offsets)
      for (double d = config.min_distance; d <= config.max_distance + 1e-9; d += config.nearest_step)
        if (consider(d, 2 * M_PI * k / config.nearest_directions, offset,
                     k * std::max(1, config.sectors) / config.nearest_directions)) {
          ++out.candidates;
          break;
        }
  int checked = 0;  // in this pass
  const auto done = [&] { return checked >= config.max_checks || out.passed >= config.enough; };
  // Whether the reach check accepts candidate i.
  const auto check = [&](std::size_t i) {
    auto& s = candidates[i];
    ++out.checked;
    ++checked;
    std::string why;
    const auto arm = reach(s.pose, why);
    if (!arm) {
      out.last_refusal = why;
      const auto kind = refusal_kind(why);
      auto it = std::find_if(out.refusals.begin(), out.refusals.end(), [&](const auto& r) { return r.first == kind; });
      if (it == out.refusals.end()) out.refusals.emplace_back(kind, 1);
      else ++it->second;
      return false;
    }
    ++out.passed;
    s.arm = *arm;
    s.cost += config.arm_weight * *arm;
    if (!out.best || s.cost < out.best->cost) out.best = s;
    return true;
  };
  // Cheapest first (the candidate order breaks ties, so runs repeat); the
  // candidates of a sector refused often wait for a second pass.
  const auto pass = [&](bool in_margin) {
    std::vector<std::size_t> order, later;
    for (std::size_t i = 0; i < candidates.size(); ++i)
      if ((candidates[i].closer > 0) == in_margin) order.push_back(i);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return candidates[a].cost < candidates[b].cost; });
    checked = 0;
    std::vector<int> refused(static_cast<std::size_t>(std::max(1, config.sectors)), 0);
    for (const auto i : order) {
      if (done() || candidates[i].cost >= config.beat) break;  // the rest are no cheaper
      auto& n = refused[static_cast<std::size_t>(sector_of[i])];
      if (n >= config.sector_refusals) later.push_back(i);
      else if (!check(i)) ++n;
    }
    for (const auto i : later) {
      if (done()) break;
      if (candidates[i].cost < config.beat) check(i);
    }
  };
  // A pose in the margin, approached straight, only when none outside it
  // will do: it has a budget of checks of its own.
  if (config.outside) pass(false);
  if (config.inside && !out.best) pass(true);
  std::stable_sort(out.refusals.begin(), out.refusals.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

std::string refusal_kind(const std::string& why) { return text::numbers_as_hash(why); }

std::string explain(const StandChoice& c, const StandConfig& config, const std::string& what) {
  if (c.best) return "";
  if (c.free == 0)
    return fmt::format("no free floor for the robot within {:.2f} m ({} poses tried)", config.max_distance,
                       c.candidates);
  if (c.reachable == 0)
    return fmt::format("none of the {} free stand-points within {:.2f} m can be driven to", c.free,
                       config.max_distance);
  std::string why;
  for (std::size_t i = 0; i < c.refusals.size() && i < 2; ++i)
    why += fmt::format("; {} of them: {}", c.refusals[i].second, c.refusals[i].first);
  if (!c.last_refusal.empty()) why += "; the last: " + c.last_refusal;
  return fmt::format("no stand-point within {:.2f} m has {} ({} checked of {} reachable{})", config.max_distance,
                     what, c.checked, c.reachable, why);
}

}  // namespace tiago::bt
