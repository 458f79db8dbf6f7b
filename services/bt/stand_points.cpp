#include "services/bt/stand_points.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numeric>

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

}  // namespace

StandChoice choose_stand(const grid::OccupancyGrid& cs, const grid::Grid<float>& walk, const Eigen::Vector2d& target,
                         const StandConfig& config, const ReachCheck& reach) {
  StandChoice out;
  std::vector<Stand> candidates;
  std::vector<int> sector_of;  ///< per candidate
  const int rings = static_cast<int>(std::floor((config.max_distance - config.min_distance) / config.distance_step + 1e-9)) + 1;
  for (int r = 0; r < rings; ++r) {
    const double d = config.min_distance + r * config.distance_step;
    for (int k = 0; k < config.directions; ++k) {
      const double a = 2 * M_PI * k / config.directions;
      const Eigen::Vector2d p = target + d * Eigen::Vector2d(std::cos(a), std::sin(a));
      const double facing = std::atan2(target.y() - p.y(), target.x() - p.x());
      for (double offset : config.yaw_offsets) {
        ++out.candidates;
        const double yaw = std::remainder(facing + offset, 2 * M_PI);
        const Eigen::Vector2d back = p - config.back_off * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
        if (!standable(cs, p, config.max_cspace) || !standable(cs, back, config.max_cspace)) continue;
        ++out.free;
        const auto c = cs.info.cell_of(p);
        const float w = walk.info == cs.info ? walk[c] : INFINITY;
        if (!std::isfinite(w)) continue;
        ++out.reachable;
        Stand s;
        s.pose = {p.x(), p.y(), yaw};
        s.walk = w;
        s.cost = w + config.cspace_weight * cspace_at(cs, p) / 99.0 +
                 config.reach_weight * std::max(0.0, d - config.comfortable);
        candidates.push_back(s);
        sector_of.push_back(k * std::max(1, config.sectors) / config.directions);
      }
    }
  }
  // Cheapest first (the candidate order breaks ties, so runs repeat); the
  // candidates of a sector refused often wait for a second pass.
  std::vector<std::size_t> order(candidates.size()), later;
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return candidates[a].cost < candidates[b].cost; });
  const auto done = [&] { return out.checked >= config.max_checks || out.passed >= config.enough; };
  // Whether the reach check accepts candidate i.
  const auto check = [&](std::size_t i) {
    auto& s = candidates[i];
    ++out.checked;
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
  std::vector<int> refused(static_cast<std::size_t>(std::max(1, config.sectors)), 0);
  for (const auto i : order) {
    if (done()) break;
    auto& n = refused[static_cast<std::size_t>(sector_of[i])];
    if (n >= config.sector_refusals) later.push_back(i);
    else if (!check(i)) ++n;
  }
  for (const auto i : later) {
    if (done()) break;
    check(i);
  }
  std::stable_sort(out.refusals.begin(), out.refusals.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

std::string refusal_kind(const std::string& why) {
  std::string out;
  for (std::size_t i = 0; i < why.size();) {
    const bool sign = why[i] == '-' && i + 1 < why.size() && std::isdigit(static_cast<unsigned char>(why[i + 1]));
    if (!sign && !std::isdigit(static_cast<unsigned char>(why[i]))) {
      out += why[i++];
      continue;
    }
    i += sign ? 1 : 0;
    while (i < why.size() && (std::isdigit(static_cast<unsigned char>(why[i])) || why[i] == '.')) ++i;
    out += '#';
  }
  return out;
}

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
