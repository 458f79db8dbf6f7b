#pragma once
/// @file
/// Order statistics for the benchmark programs' figures.

#include <algorithm>
#include <cmath>
#include <vector>

namespace tiago::stats {

/// The q-quantile (0..1), interpolating between order statistics; NaN for none.
inline double percentile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

}  // namespace tiago::stats
