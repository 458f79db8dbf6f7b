#include "services/manipulation/arm_scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tiago::manipulation {

namespace {

/// The dilation (a cell is set if any cell of the square round it is) or
/// the erosion (if every one is) of a binary grid, over a square of
/// half-width k, separably, with a running count of the set cells in the
/// window: O(w h) whatever k. Built for every scene, the scan of each
/// window was 14 % of the behaviour tree's CPU while it chose place spots.
/// Beyond the grid counts as unset for a dilation, set for an erosion.
std::vector<std::uint8_t> square_filter(const std::vector<std::uint8_t>& in, int w, int h, int k, bool dilate) {
  const int outside = dilate ? 0 : 1;
  const int window = 2 * k + 1;
  // One pass along `lines` lines of `n` cells, `along` apart, `across` between lines.
  auto pass = [&](const std::vector<std::uint8_t>& src, int n, int lines, int along, int across) {
    std::vector<std::uint8_t> out(src.size());
    for (int l = 0; l < lines; ++l) {
      const std::size_t first = static_cast<std::size_t>(l) * static_cast<std::size_t>(across);
      auto set = [&](int i) { return i < 0 || i >= n ? outside : (src[first + static_cast<std::size_t>(i * along)] != 0); };
      int count = 0;
      for (int d = -k; d <= k; ++d) count += set(d);
      for (int i = 0; i < n; ++i) {
        out[first + static_cast<std::size_t>(i * along)] = dilate ? count > 0 : count == window;
        count += set(i + k + 1) - set(i - k);
      }
    }
    return out;
  };
  return pass(pass(in, w, h, 1, w), h, w, w, 1);
}

/// Sets in `occ` the convex hull of each group of `obstacles` that lie
/// within 2 k cells of one another (a chair's legs), each group no wider
/// than `max_cells` in x and in y: a square closing only fills what an
/// axis-aligned square spans, and leaves the edges of a chair turned by
/// 10 degrees open between its legs, where a finger then meets the seat.
void fill_small_groups(const std::vector<std::uint8_t>& obstacles, std::vector<std::uint8_t>& occ, int w, int h, int k,
                       int max_cells) {
  const auto linked = square_filter(obstacles, w, h, k, true);
  std::vector<int> group(occ.size(), -1);
  std::vector<int> stack;
  std::vector<Eigen::Vector2d> corners;
  int next = 0;
  for (int start = 0; start < w * h; ++start) {
    if (!linked[static_cast<std::size_t>(start)] || group[static_cast<std::size_t>(start)] >= 0) continue;
    // The group: a flood fill of the dilated cells, the obstacle cells in it.
    corners.clear();
    int x_lo = w, x_hi = -1, y_lo = h, y_hi = -1;
    stack.assign(1, start);
    group[static_cast<std::size_t>(start)] = next;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int x = i % w, y = i / w;
      if (obstacles[static_cast<std::size_t>(i)]) {
        x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x), y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
        for (int c = 0; c < 4; ++c) corners.emplace_back(x + (c & 1), y + (c >> 1));
      }
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          const auto j = static_cast<std::size_t>(yy * w + xx);
          if (linked[j] && group[j] < 0) {
            group[j] = next;
            stack.push_back(static_cast<int>(j));
          }
        }
    }
    ++next;
    if (x_hi < 0 || x_hi - x_lo >= max_cells || y_hi - y_lo >= max_cells) continue;
    // Andrew's monotone chain over the cells' corners, counter-clockwise.
    std::sort(corners.begin(), corners.end(),
              [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<Eigen::Vector2d> hull(2 * corners.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      while (n >= 2 && cross(hull[n - 2], hull[n - 1], corners[i]) <= 0) --n;
      hull[n++] = corners[i];
    }
    for (std::size_t i = corners.size() - 1, lower = n + 1; i-- > 0;) {
      while (n >= lower && cross(hull[n - 2], hull[n - 1], corners[i]) <= 0) --n;
      hull[n++] = corners[i];
    }
    hull.resize(n - 1);  // the last point is the first
    for (int y = y_lo; y <= y_hi; ++y)
      for (int x = x_lo; x <= x_hi; ++x) {
        const Eigen::Vector2d centre(x + 0.5, y + 0.5);
        bool inside = true;
        for (std::size_t i = 0; i < hull.size() && inside; ++i)
          inside = cross(hull[i], hull[(i + 1) % hull.size()], centre) >= 0;
        if (inside) occ[static_cast<std::size_t>(y * w + x)] = 1;
      }
  }
}

/// m: a lidar hit this near a surface's edge is what holds the surface up
/// (a worktop's plinth set back 1 cm, a table's leg), seen through the
/// lidar's noise and the map's cells, not an obstacle of unknown height
/// standing in front of it.
constexpr double kSurfaceSupport = 0.06;

bool on_a_surface(const places::Places& places, const Eigen::Vector2d& p) {
  return std::any_of(places.surfaces.begin(), places.surfaces.end(),
                     [&](const places::Surface& s) { return s.distance(p) <= kSurfaceSupport; });
}

}  // namespace

ArmScene::ArmScene(const places::Places& places, const grid::GridInfo& map_info,
                   const std::vector<std::int8_t>& map_cells, const std::vector<SceneObject>& objects,
                   const SceneConfig& config)
    : config_(config) {
  if (!(config.resolution > 0) || !(config.margin >= 0) || !(config.surface_margin >= 0) || !(config.seen_margin >= 0) || !(config.unknown_height > 0) || !(config.close_gaps >= 0) ||
      !(config.fill_groups_up_to >= 0) || !(config.padding >= 0))
    throw std::invalid_argument("scene: resolution and unknown_height must be positive, margins, close_gaps, fill_groups_up_to and padding not negative");
  const bool with_map = map_info.size() > 0;
  if (with_map && map_cells.size() != map_info.size())
    throw std::invalid_argument(fmt::format("scene: the map has {} cells, its info says {}", map_cells.size(),
                                            map_info.size()));
  if (with_map && !(map_info.resolution > 0)) throw std::invalid_argument("scene: the map's resolution is not positive");

  // The grid covers everything the scene holds.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  auto include = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(b);
  };
  if (with_map) include(map_info.origin, map_info.max());
  for (const auto& s : places.surfaces) include(s.lo(), s.hi());
  for (const auto& o : objects)
    include(o.centre - Eigen::Vector2d::Constant(o.radius), o.centre + Eigen::Vector2d::Constant(o.radius));
  if (!(hi.x() > lo.x() && hi.y() > lo.y())) return;  // nothing: an empty scene
  const Eigen::Vector2d pad = Eigen::Vector2d::Constant(config.padding + config.resolution);
  info_ = grid::covering(lo - pad, hi + pad, config.resolution);
  tops_.assign(info_.size(), kNothing);
  blocks_x_ = (info_.width + kBlock - 1) / kBlock;
  blocks_y_ = (info_.height + kBlock - 1) / kBlock;
  block_reach_.assign(static_cast<std::size_t>(blocks_x_) * static_cast<std::size_t>(blocks_y_), kNothing);
  kinds_.assign(info_.size(), SourceKind::kNone);
  sources_.assign(info_.size(), 0);

  for (std::size_t i = 0; i < places.surfaces.size(); ++i) {
    const auto& s = places.surfaces[i];
    names_.push_back(s.name);
    const auto a = info_.cell_of(s.lo()), b = info_.cell_of(s.hi());
    for (int y = a.y; y <= b.y; ++y)
      for (int x = a.x; x <= b.x; ++x)
        if (s.contains(info_.centre({x, y})))
          raise({x, y}, static_cast<float>(s.height), SourceKind::kSurface, static_cast<std::uint16_t>(i));
  }

  if (with_map) {
    // The lidar's obstacles off every surface (under a surface the surface
    // already stands for them), with the gaps between them closed.
    const int w = map_info.width, h = map_info.height;
    std::vector<std::uint8_t> occ(map_info.size(), 0), anywhere(map_info.size(), 0);
    for (std::size_t i = 0; i < occ.size(); ++i) {
      anywhere[i] = map_cells[i] >= config.occupied_threshold;
      occ[i] = anywhere[i] && !on_a_surface(places, map_info.centre(map_info.cell(static_cast<int>(i))));
    }
    const int k = static_cast<int>(std::lround(config.close_gaps / map_info.resolution));
    if (k > 0) {
      occ = square_filter(square_filter(occ, w, h, k, true), w, h, k, false);
      // The groups with what stands under a surface: a chair pushed in
      // under the table's edge has two legs there, and its seat sticks out.
      fill_small_groups(anywhere, occ, w, h, k,
                        static_cast<int>(std::lround(config.fill_groups_up_to / map_info.resolution)));
    }
    const double eps = 1e-6;
    for (std::size_t i = 0; i < occ.size(); ++i) {
      if (!occ[i]) continue;
      const auto c = map_info.cell(static_cast<int>(i));
      const Eigen::Vector2d corner = map_info.origin + map_info.resolution * Eigen::Vector2d(c.x, c.y);
      if (on_a_surface(places, corner + Eigen::Vector2d::Constant(map_info.resolution / 2))) continue;
      const auto a = info_.cell_of(corner + Eigen::Vector2d::Constant(eps));
      const auto b = info_.cell_of(corner + Eigen::Vector2d::Constant(map_info.resolution - eps));
      for (int y = a.y; y <= b.y; ++y)
        for (int x = a.x; x <= b.x; ++x)
          raise({x, y}, static_cast<float>(config.unknown_height), SourceKind::kMapObstacle, 0);
    }
  }

  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    const auto index = static_cast<std::uint16_t>(names_.size());
    names_.push_back(o.name);
    const Eigen::Vector2d r = Eigen::Vector2d::Constant(o.radius);
    const auto a = info_.cell_of(o.centre - r), b = info_.cell_of(o.centre + r);
    for (int y = a.y; y <= b.y; ++y)
      for (int x = a.x; x <= b.x; ++x)
        if ((info_.centre({x, y}) - o.centre).norm() <= o.radius)
          raise({x, y}, static_cast<float>(o.top), SourceKind::kObject, index);
  }
}

void ArmScene::add_seen_heights(const grid::GridInfo& seen, const std::vector<std::int8_t>& cm,
                                const std::vector<Eigen::Vector2d>& clear) {
  if (cm.size() != seen.size())
    throw std::invalid_argument(fmt::format("scene: the height map has {} cells, its info says {}", cm.size(),
                                            seen.size()));
  if (empty() || seen.size() == 0) return;
  // The highest surface top within seen_edge of each cell (a max filter,
  // rows then columns): a surface's edge seen from a pose known to a
  // centimetre or two (gps, compass) is the surface, whichever cell near it
  // it falls in. Surfaces only: a detected box's column is narrower than
  // the box (its yaw is not detected), and its faces the camera saw next to
  // the column are the box (level 2, seed 1: a finger touched the corner of
  // a box 1 cm from the jar it grasped).
  const int k = static_cast<int>(std::ceil(config_.seen_edge / info_.resolution - 1e-9));
  const auto surface_top = [&](grid::Cell c) { return kind(c) == SourceKind::kSurface ? top(c) : kNothing; };
  std::vector<float> rows(tops_.size(), kNothing), near(tops_.size(), kNothing);
  for (int y = 0; y < info_.height; ++y)
    for (int x = 0; x < info_.width; ++x) {
      float m = kNothing;
      for (int d = std::max(0, x - k); d <= std::min(info_.width - 1, x + k); ++d) m = std::max(m, surface_top({d, y}));
      rows[static_cast<std::size_t>(info_.index({x, y}))] = m;
    }
  for (int y = 0; y < info_.height; ++y)
    for (int x = 0; x < info_.width; ++x) {
      float m = kNothing;
      for (int d = std::max(0, y - k); d <= std::min(info_.height - 1, y + k); ++d)
        m = std::max(m, rows[static_cast<std::size_t>(info_.index({x, d}))]);
      near[static_cast<std::size_t>(info_.index({x, y}))] = m;
    }
  const double eps = 1e-6;
  for (std::size_t i = 0; i < cm.size(); ++i) {
    if (cm[i] < 0) continue;
    const double h = cm[i] / 100.0;
    if (h < config_.seen_min_height) continue;
    const auto c = seen.cell(static_cast<int>(i));
    const Eigen::Vector2d centre = seen.centre(c);
    if (std::any_of(clear.begin(), clear.end(),
                    [&](const Eigen::Vector2d& p) { return (p - centre).norm() < config_.seen_clear_radius; }))
      continue;
    const Eigen::Vector2d corner = seen.origin + seen.resolution * Eigen::Vector2d(c.x, c.y);
    const auto a = info_.cell_of(corner + Eigen::Vector2d::Constant(eps));
    const auto b = info_.cell_of(corner + Eigen::Vector2d::Constant(seen.resolution - eps));
    for (int y = a.y; y <= b.y; ++y)
      for (int x = a.x; x <= b.x; ++x) {
        if (!info_.contains({x, y})) continue;
        const float known = std::max(near[static_cast<std::size_t>(info_.index({x, y}))], top({x, y}));
        if (h > known + config_.seen_tolerance) raise({x, y}, static_cast<float>(h), SourceKind::kSeen, 0);
      }
  }
}

void ArmScene::raise(grid::Cell c, float top, SourceKind kind, std::uint16_t source) {
  if (!info_.contains(c)) return;
  const auto i = static_cast<std::size_t>(info_.index(c));
  if (top <= tops_[i]) return;
  tops_[i] = top;
  auto& block = block_reach_[static_cast<std::size_t>((c.y / kBlock) * blocks_x_ + c.x / kBlock)];
  // A micrometre up: a bound, whatever float's rounding of the sum.
  block = std::max(block, top + static_cast<float>(margin(kind)) + 1e-6f);
  kinds_[i] = kind;
  sources_[i] = source;
}

SourceKind ArmScene::kind(grid::Cell c) const {
  return info_.contains(c) ? kinds_[static_cast<std::size_t>(info_.index(c))] : SourceKind::kNone;
}

std::string ArmScene::what(grid::Cell c) const {
  switch (kind(c)) {
    case SourceKind::kNone: return "";
    case SourceKind::kMapObstacle: return "an obstacle of the map";
    case SourceKind::kSeen: return "something the camera saw";
    case SourceKind::kSurface:
    case SourceKind::kObject: return names_[sources_[static_cast<std::size_t>(info_.index(c))]];
  }
  return "";
}

}  // namespace tiago::manipulation
