#include "services/mapping/occupancy_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tiago::mapping {

namespace {

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

/// Beams on each side of a no-return that tell a dropout from open space.
constexpr std::size_t kDropoutNeighbours = 2;

}  // namespace

OccupancyMapper::OccupancyMapper(const MapperConfig& config)
    : config_(config), info_(grid::covering(config.min, config.max, config.resolution)) {
  if (!(config.occupied_above > 0.5 && config.occupied_above < 1) ||
      !(config.free_below > 0 && config.free_below < 0.5))
    throw std::invalid_argument("mapper: thresholds must satisfy 0 < free_below < 0.5 < occupied_above < 1");
  log_odds_.assign(info_.size(), 0.0f);
  seen_.assign(info_.size(), 0);
}

void OccupancyMapper::update(int index, float delta) {
  auto& l = log_odds_[static_cast<std::size_t>(index)];
  l = std::clamp(l + delta, static_cast<float>(config_.log_odds_min), static_cast<float>(config_.log_odds_max));
  seen_[static_cast<std::size_t>(index)] = 1;
  ++cells_updated_;
}

bool OccupancyMapper::grow_to_contain(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d lo = a.cwiseMin(b), hi = a.cwiseMax(b);
  const Eigen::Vector2d new_lo = lo.cwiseMin(info_.origin), new_hi = hi.cwiseMax(info_.max());
  if (!((new_hi - new_lo).maxCoeff() <= config_.max_extent)) return false;
  const grid::Cell c0 = info_.cell_of(lo), c1 = info_.cell_of(hi);
  if (info_.contains(c0) && info_.contains(c1)) return true;
  // Grow by whole cells (the old cells keep their place) and by a metre
  // more than needed, so that a robot at the edge does not regrow each scan.
  const int pad = static_cast<int>(std::ceil(1.0 / info_.resolution));
  const int left = c0.x < 0 ? pad - c0.x : 0;
  const int bottom = c0.y < 0 ? pad - c0.y : 0;
  const int right = c1.x >= info_.width ? c1.x - info_.width + 1 + pad : 0;
  const int top = c1.y >= info_.height ? c1.y - info_.height + 1 + pad : 0;
  grid::GridInfo grown = info_;
  grown.width += left + right;
  grown.height += bottom + top;
  grown.origin -= info_.resolution * Eigen::Vector2d(left, bottom);
  std::vector<float> l(grown.size(), 0.0f);
  std::vector<std::uint8_t> s(grown.size(), 0);
  for (int y = 0; y < info_.height; ++y) {
    const auto from = static_cast<std::size_t>(y * info_.width);
    const auto to = static_cast<std::size_t>((y + bottom) * grown.width + left);
    std::copy_n(log_odds_.begin() + static_cast<long>(from), info_.width, l.begin() + static_cast<long>(to));
    std::copy_n(seen_.begin() + static_cast<long>(from), info_.width, s.begin() + static_cast<long>(to));
  }
  info_ = grown;
  log_odds_.swap(l);
  seen_.swap(s);
  return true;
}

void OccupancyMapper::integrate(const Pose2& lidar, const Scan& scan) {
  if (!std::isfinite(lidar.x) || !std::isfinite(lidar.y) || !std::isfinite(lidar.yaw)) return;
  const Eigen::Vector2d origin(lidar.x, lidar.y);
  const float hit = static_cast<float>(config_.log_odds_hit);
  const float miss = static_cast<float>(config_.log_odds_miss);
  const auto returned = [&](std::size_t i) {
    const double r = scan.ranges[i];
    return std::isfinite(r) && r >= scan.range_min && r < scan.range_max;
  };
  for (std::size_t i = 0; i < scan.ranges.size(); ++i) {
    const double r = scan.ranges[i];
    if (std::isnan(r) || r < scan.range_min) continue;
    double reach = returned(i) ? r : scan.range_max;
    if (!returned(i)) {
      // A beam that returned nothing beside beams that did is a dropout,
      // not open space: it frees the cells only up to short of the nearest
      // of its neighbours' returns. Freed to the maximum range, the 1 % of
      // dropped beams at level 2 went through the walls, and the floor
      // outside the room read as known and free.
      for (std::size_t j = i > kDropoutNeighbours ? i - kDropoutNeighbours : 0;
           j <= std::min(scan.ranges.size() - 1, i + kDropoutNeighbours); ++j)
        if (j != i && returned(j)) reach = std::min(reach, scan.ranges[j] - info_.resolution);
      if (reach <= 0) continue;
    }
    if (!std::isfinite(reach)) continue;
    const double a = scan.angle_min + static_cast<double>(i) * scan.angle_increment;
    const Eigen::Vector2d dir_lidar(std::cos(a), std::sin(a));
    if (returned(i) && config_.body_radius > 0 && (r * dir_lidar - config_.body_centre).norm() < config_.body_radius)
      continue;
    const double wa = lidar.yaw + a;
    const Eigen::Vector2d end = origin + reach * Eigen::Vector2d(std::cos(wa), std::sin(wa));
    if (config_.grow && !grow_to_contain(origin, end)) continue;

    // Every cell the beam crosses is free, so that none is skipped at a corner.
    const grid::Cell last = info_.cell_of(end);
    grid::walk_segment(info_, origin, end, [&](grid::Cell c) {
      if (!(c == last) && info_.contains(c)) update(info_.index(c), miss);
      return true;
    });
    if (info_.contains(last)) update(info_.index(last), returned(i) ? hit : miss);
  }
  ++scans_;
}

void OccupancyMapper::observe_free_disc(const Eigen::Vector2d& centre, double radius) {
  if (!centre.allFinite()) return;
  if (config_.grow &&
      !grow_to_contain(centre - Eigen::Vector2d::Constant(radius), centre + Eigen::Vector2d::Constant(radius)))
    return;
  const grid::Cell lo = info_.cell_of(centre - Eigen::Vector2d::Constant(radius));
  const grid::Cell hi = info_.cell_of(centre + Eigen::Vector2d::Constant(radius));
  for (int y = std::max(0, lo.y); y <= std::min(info_.height - 1, hi.y); ++y)
    for (int x = std::max(0, lo.x); x <= std::min(info_.width - 1, hi.x); ++x)
      if ((info_.centre({x, y}) - centre).norm() <= radius)
        update(info_.index({x, y}), static_cast<float>(config_.log_odds_miss));
}

void OccupancyMapper::seed(const grid::OccupancyGrid& map) {
  info_ = map.info;
  log_odds_.assign(info_.size(), 0.0f);
  seen_.assign(info_.size(), 0);
  for (std::size_t i = 0; i < map.data.size() && i < log_odds_.size(); ++i) {
    const int v = map.data[i];
    if (v < 0) continue;
    const double p = std::clamp(v / 100.0, 0.01, 0.99);
    log_odds_[i] = std::clamp(logit(p), static_cast<float>(config_.log_odds_min), static_cast<float>(config_.log_odds_max));
    seen_[i] = 1;
  }
}

grid::OccupancyGrid OccupancyMapper::occupancy() const {
  grid::OccupancyGrid out(info_, grid::kUnknown);
  const float occ = logit(config_.occupied_above), fr = logit(config_.free_below);
  for (std::size_t i = 0; i < log_odds_.size(); ++i) {
    if (!seen_[i]) continue;
    const float l = log_odds_[i];
    if (l >= occ) {
      out.data[i] = grid::kOccupied;
    } else if (l <= fr) {
      out.data[i] = grid::kFree;
    } else {
      const double p = 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(l)));
      out.data[i] = static_cast<std::int8_t>(std::clamp(std::lround(100 * p), 1L, 99L));
    }
  }
  return out;
}

}  // namespace tiago::mapping
