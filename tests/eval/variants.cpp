#include "tests/eval/variants.hpp"

#include "common/config.hpp"
#include "common/robot/kinematics.hpp"

#include <yaml-cpp/yaml.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>

namespace tiago::eval {
namespace {

using sim::UprightSolid;

constexpr double kPi = 3.14159265358979323846;

// The floor grid. A cell is free for the robot when its centre is at least
// the footprint radius plus half a cell from every obstacle: the clearance
// is 1-Lipschitz, so a step between the centres of two free neighbours
// keeps the footprint clear.
constexpr double kCell = 0.025;                          // m
constexpr double kStepMargin = kCell / 2;                // m
constexpr double kHalfDiagonal = kCell * 0.70710678118;  // m, a point to its cell's centre at most

// The levels' ranges (variants.hpp).
constexpr double kStartClearance = 0.2;        // m round the footprint
constexpr double kEdgeMargin = 0.06;           // m from a jar's outline to its worktop's edges
constexpr double kJarSpacing = 0.15;           // m, centre to centre
constexpr double kJarBoxGap = 0.01;            // m from a jar to a box
constexpr double kChairShift = 0.10;           // m
constexpr double kChairTurn = 20 * kPi / 180;  // rad
constexpr double kChairGap = 0.05;             // m between a chair moved anywhere and another chair
constexpr double kTableBoxMargin = 0.05;       // m from a box to the table's edges
constexpr double kTableBoxGap = 0.05;          // m between boxes on the table
constexpr double kPlaceClearance = 0.03;       // m from a place for a jar on the table to a box
constexpr double kPlaceStep = 0.03;            // m between the places tried
constexpr double kMotionStep = 0.05;           // m between the poses of a push that are checked
constexpr double kMotionClearance = 0.1;       // m from a pushed chair to the robot's start footprint
// Like the stock kitchen's: objects stand 1 mm into their surface, and the
// world loader lets them sink 2 mm.
constexpr double kSink = 0.001;
constexpr double kBaseTolerance = 0.002;
// A fixture whose bottom is this low stands on the floor (walls, legs,
// cabinets), m.
constexpr double kStandsOnFloor = 0.01;

// Local redraws of one step before the whole draw is given up.
constexpr int kChairTries = 100;
constexpr int kMoveTries = 500;
constexpr int kBoxTries = 100;
constexpr int kJarTries = 300;
constexpr int kMotionTries = 100;

/// Uniform numbers from std::mt19937_64's raw output (its sequence is fixed
/// by the standard; the library's distributions are not).
class Rng {
 public:
  Rng(int level, std::uint64_t seed) : g_(mix(static_cast<std::uint64_t>(level) * 0x9E3779B97F4A7C15ull ^ seed)) {}
  explicit Rng(std::uint64_t seed) : g_(mix(seed)) {}
  /// [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// An integer in [0, n), n > 0.
  std::size_t below(std::size_t n) { return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n))); }

 private:
  /// splitmix64's finaliser, so that nearby seeds start far apart.
  static std::uint64_t mix(std::uint64_t z) {
    z += 0x9E3779B97F4A7C15ull;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  std::mt19937_64 g_;
};

/// Values are written with 4 decimals (0.1 mm, 0.1 mrad) and checked as
/// written: the rounded double is the one the file parses back to.
double q4(double v) {
  const double r = std::round(v * 1e4) / 1e4;
  return r == 0 ? 0.0 : r;
}
std::string text4(double v) { return fmt::format("{:.4f}", q4(v)); }

Eigen::Vector2d rotate(double yaw, const Eigen::Vector2d& v) { return Eigen::Rotation2Dd(yaw) * v; }

/// A grid over the world's bounds holding each cell centre's clearance
/// from the robot's obstacles, capped at `cap` (larger clearances are
/// never asked about).
struct FloorGrid {
  Eigen::Vector2d origin;
  int nx{0}, ny{0};
  double cap{0};  ///< m
  std::vector<double> clearance;

  FloorGrid(const Eigen::Vector2d& min, const Eigen::Vector2d& max, double cap_m)
      : origin(min),
        nx(static_cast<int>(std::ceil((max.x() - min.x()) / kCell))),
        ny(static_cast<int>(std::ceil((max.y() - min.y()) / kCell))),
        cap(cap_m),
        clearance(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), cap_m) {}

  std::size_t size() const { return clearance.size(); }
  std::size_t index(int i, int j) const { return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i); }
  Eigen::Vector2d centre(int i, int j) const { return origin + kCell * Eigen::Vector2d(i + 0.5, j + 0.5); }
  Eigen::Vector2d centre(std::size_t k) const {
    return centre(static_cast<int>(k % static_cast<std::size_t>(nx)), static_cast<int>(k / static_cast<std::size_t>(nx)));
  }
  /// The cell holding p, if p is on the grid.
  std::optional<std::size_t> cell_of(const Eigen::Vector2d& p) const {
    const int i = static_cast<int>(std::floor((p.x() - origin.x()) / kCell));
    const int j = static_cast<int>(std::floor((p.y() - origin.y()) / kCell));
    if (i < 0 || j < 0 || i >= nx || j >= ny) return std::nullopt;
    return index(i, j);
  }

  /// Lowers the clearance of the cells near `s` to their distance from it.
  void carve(const UprightSolid& s) {
    const double r = (s.kind == UprightSolid::Kind::kCylinder ? s.half.x() : s.half.norm()) + cap;
    const int i0 = std::max(0, static_cast<int>(std::floor((s.centre.x() - r - origin.x()) / kCell)));
    const int i1 = std::min(nx - 1, static_cast<int>(std::ceil((s.centre.x() + r - origin.x()) / kCell)));
    const int j0 = std::max(0, static_cast<int>(std::floor((s.centre.y() - r - origin.y()) / kCell)));
    const int j1 = std::min(ny - 1, static_cast<int>(std::ceil((s.centre.y() + r - origin.y()) / kCell)));
    // sim::horizontal_distance() with the rotation taken out of the loop.
    const double cy = std::cos(s.yaw), sy = std::sin(s.yaw);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const Eigen::Vector2d d = centre(i, j) - s.centre;
        double distance = 0;
        if (s.kind == UprightSolid::Kind::kCylinder) {
          distance = std::max(0.0, d.norm() - s.half.x());
        } else {
          const double lx = std::abs(cy * d.x() + sy * d.y()) - s.half.x(), ly = std::abs(-sy * d.x() + cy * d.y()) - s.half.y();
          const double ox = std::max(lx, 0.0), oy = std::max(ly, 0.0);
          distance = std::sqrt(ox * ox + oy * oy);
        }
        double& c = clearance[index(i, j)];
        c = std::min(c, distance);
      }
  }
};

/// Side-connected components of the cells whose clearance is at least
/// `min_clearance`: a label per cell (-1 blocked) and each label's size.
struct Components {
  std::vector<int> label;
  std::vector<std::size_t> sizes;

  Components() = default;
  Components(const FloorGrid& g, double min_clearance) : label(g.size(), -1) {
    std::deque<std::size_t> todo;
    for (std::size_t start = 0; start < g.size(); ++start) {
      if (label[start] >= 0 || g.clearance[start] < min_clearance) continue;
      const int id = static_cast<int>(sizes.size());
      sizes.push_back(0);
      label[start] = id;
      todo.push_back(start);
      while (!todo.empty()) {
        const std::size_t k = todo.front();
        todo.pop_front();
        ++sizes.back();
        const int i = static_cast<int>(k % static_cast<std::size_t>(g.nx)), j = static_cast<int>(k / static_cast<std::size_t>(g.nx));
        const int ni[] = {i + 1, i - 1, i, i}, nj[] = {j, j, j + 1, j - 1};
        for (int n = 0; n < 4; ++n) {
          if (ni[n] < 0 || nj[n] < 0 || ni[n] >= g.nx || nj[n] >= g.ny) continue;
          const std::size_t m = g.index(ni[n], nj[n]);
          if (label[m] >= 0 || g.clearance[m] < min_clearance) continue;
          label[m] = id;
          todo.push_back(m);
        }
      }
    }
  }
  /// The largest component (the first of equals), or -1 if there is none.
  int largest() const {
    int best = -1;
    for (std::size_t c = 0; c < sizes.size(); ++c)
      if (best < 0 || sizes[c] > sizes[static_cast<std::size_t>(best)]) best = static_cast<int>(c);
    return best;
  }
};

/// One dimension of the squared Euclidean distance transform of sampled
/// functions (Felzenszwalb and Huttenlocher, "Distance Transforms of Sampled
/// Functions", Theory of Computing 8, 2012): d[q] = min_p (q - p)^2 + f[p].
void distance_transform_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v,
                           std::vector<double>& z) {
  // f holds a large finite value (not infinity) where there is no site, so
  // that the intersections below stay finite.
  const int n = static_cast<int>(f.size());
  auto at = [](auto& a, int i) -> auto& { return a[static_cast<std::size_t>(i)]; };
  auto cross = [&](int q, int p) { return ((at(f, q) + double(q) * q) - (at(f, p) + double(p) * p)) / (2.0 * (q - p)); };
  int k = 0;
  at(v, 0) = 0;
  at(z, 0) = -std::numeric_limits<double>::infinity();
  at(z, 1) = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    double s = cross(q, at(v, k));
    while (s <= at(z, k)) {
      --k;
      s = cross(q, at(v, k));
    }
    ++k;
    at(v, k) = q;
    at(z, k) = s;
    at(z, k + 1) = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (at(z, k + 1) < q) ++k;
    const int p = at(v, k);
    at(d, q) = double(q - p) * (q - p) + at(f, p);
  }
}

/// Where the robot can stand: the cells of one component, and each cell's
/// squared distance (in cells) to the nearest of them.
struct StandingFloor {
  const FloorGrid* grid{nullptr};
  std::vector<char> in;    ///< per cell: a stand-point
  std::vector<double> sq;  ///< per cell: squared distance from its centre to the nearest stand-point's, cells^2
  std::size_t cells{0};

  StandingFloor(const FloorGrid& g, const Components& c, int id) : grid(&g), in(g.size(), 0), sq(g.size(), kFar) {
    for (std::size_t k = 0; k < g.size(); ++k)
      if (id >= 0 && c.label[k] == id) {
        in[k] = 1;
        sq[k] = 0;
        ++cells;
      }
    const int n = std::max(g.nx, g.ny);
    std::vector<double> f, d;
    std::vector<int> v(static_cast<std::size_t>(n) + 1);
    std::vector<double> z(static_cast<std::size_t>(n) + 2);
    f.resize(static_cast<std::size_t>(g.ny));
    d.resize(f.size());
    for (int i = 0; i < g.nx; ++i) {
      for (int j = 0; j < g.ny; ++j) f[static_cast<std::size_t>(j)] = sq[g.index(i, j)];
      distance_transform_1d(f, d, v, z);
      for (int j = 0; j < g.ny; ++j) sq[g.index(i, j)] = d[static_cast<std::size_t>(j)];
    }
    f.resize(static_cast<std::size_t>(g.nx));
    d.resize(f.size());
    for (int j = 0; j < g.ny; ++j) {
      for (int i = 0; i < g.nx; ++i) f[static_cast<std::size_t>(i)] = sq[g.index(i, j)];
      distance_transform_1d(f, d, v, z);
      for (int i = 0; i < g.nx; ++i) sq[g.index(i, j)] = d[static_cast<std::size_t>(i)];
    }
  }

  /// Whether some stand-point is within `arm` (m) of p, horizontally: the
  /// distance between the cell centres plus that of p from its centre.
  bool within(const Eigen::Vector2d& p, double arm) const {
    const auto k = grid->cell_of(p);
    const double cells_away = (arm - kHalfDiagonal) / kCell;
    return k && cells_away >= 0 && sq[*k] <= cells_away * cells_away;
  }

 private:
  /// Stands for "no stand-point": large, and finite, as the transform needs.
  static constexpr double kFar = 1e20;
};

/// What a draw decides.
struct Draft {
  sim::Pose2 start;
  std::vector<sim::Chair> chairs;        ///< all, in the base's order
  std::vector<sim::Jar> jars;            ///< the base's, moved
  std::vector<sim::Box> table_boxes;     ///< new, on the placement surface
  std::vector<std::size_t> box_template; ///< per table box: the base box it copies
  std::optional<sim::Motion> motion;
};

UprightSolid chair_footprint(const sim::ChairShape& shape, const sim::Pose2& p) {
  return {UprightSolid::Kind::kBox, {p.x, p.y}, shape.seat_size.head<2>() / 2, p.yaw, 0,
          shape.seat_height + shape.back_height};
}

}  // namespace

// ---------------------------------------------------------------- ArmReach

ArmReach::ArmReach(const robot::RobotDescription& robot, int samples, std::uint64_t seed) {
  const robot::Kinematics k(robot);
  const Eigen::Isometry3d base = k.base_link_in_world(0, 0, 0);
  std::vector<std::pair<double, double>> limits;
  for (const auto& name : k.joint_names()) {
    const auto& j = robot.joint(name);
    limits.emplace_back(j.lower, j.upper);
  }
  (void)k.pose("grasp_frame", k.neutral());  // throws std::out_of_range if there is none
  const double max_tilt = std::sin(20 * kPi / 180);
  Rng rng(seed);
  Eigen::VectorXd q(static_cast<Eigen::Index>(limits.size()));
  for (int s = 0; s < samples; ++s) {
    for (std::size_t i = 0; i < limits.size(); ++i)
      q[static_cast<Eigen::Index>(i)] = rng.uniform(limits[i].first, limits[i].second);
    const Eigen::Isometry3d g = base * k.pose("grasp_frame", q);
    if (std::abs(g.linear()(2, 0)) > max_tilt) continue;
    const double z = g.translation().z();
    if (z < 0) continue;
    const auto band = static_cast<std::size_t>(z / kBand);
    if (band >= reach_.size()) reach_.resize(band + 1, 0.0);
    reach_[band] = std::max(reach_[band], g.translation().head<2>().norm());
  }
}

double ArmReach::at(double z) const {
  if (!(z >= 0)) return 0;
  const auto band = static_cast<std::size_t>(z / kBand);
  return band < reach_.size() ? reach_[band] : 0.0;
}

double ArmReach::max() const { return reach_.empty() ? 0.0 : *std::max_element(reach_.begin(), reach_.end()); }

// --------------------------------------------------------- VariantGenerator

/// The base and everything about it that draws share.
struct VariantGenerator::Impl {
  std::string base_name;
  YAML::Node stock;  ///< the base's YAML, which the files copy
  sim::World world;
  double radius;
  ArmReach reach;
  std::vector<UprightSolid> fixed;       ///< the fixtures that are not chair parts
  std::vector<UprightSolid> obstacles;   ///< of those, the ones the robot's body meets
  FloorGrid fixed_grid;                  ///< clearance from `obstacles`
  /// The room's floor inside its walls: clear of the fixtures that stand on
  /// the floor, so under a table top too (where a chair may stand).
  Components room;
  int room_id;
  UprightSolid table;

  Variant generate(int level, std::uint64_t seed, int max_attempts) const;

  Impl(const std::string& base_yaml, const std::string& name, const robot::RobotDescription& robot)
      : base_name(name),
        world(sim::parse_world(base_yaml, name)),
        radius(robot.base.footprint_radius),
        reach(robot),
        fixed_grid(world.min, world.max, radius + kStartClearance + kCell),
        room(),
        room_id(-1) {
    const sim::World& w = world;
    if (w.worktops.empty())
      throw config::ConfigError(name, "worktops", "the variants put the jars on worktops: name at least one");
    if (w.placement_surface.empty())
      throw config::ConfigError(name, "placement_surface", "the variants need the surface the jars go to");
    try {
      stock = YAML::Load(base_yaml);
    } catch (const YAML::Exception& e) {
      throw config::ConfigError(name, "", fmt::format("not valid YAML: {}", e.what()));
    }
    table = sim::solid_of(w.fixture(w.placement_surface));
    std::set<std::string> chair_parts;
    for (const auto& c : w.chairs)
      for (const auto& p : sim::chair_parts(w.chair_shape, c)) chair_parts.insert(p.name);
    for (const auto& f : w.fixtures) {
      if (chair_parts.count(f.name)) continue;
      fixed.push_back(sim::solid_of(f));
      if (fixed.back().z_lo < kRobotBodyTop) obstacles.push_back(fixed.back());
    }
    for (const auto& s : obstacles) fixed_grid.carve(s);
    FloorGrid standing(world.min, world.max, kCell);
    for (const auto& s : fixed)
      if (s.z_lo <= kStandsOnFloor) standing.carve(s);
    room = Components(standing, kStepMargin);
    room_id = room.largest();
  }

  bool in_room(const Eigen::Vector2d& p) const {
    const auto k = fixed_grid.cell_of(p);  // the same cells as the room's
    return k && room_id >= 0 && room.label[*k] == room_id;
  }

  /// Whether chair `i` at `p` meets no fixture and no other chair, part by part.
  bool chair_fits(std::size_t i, const sim::Pose2& p, const std::vector<sim::Chair>& chairs) const {
    if (!in_room({p.x, p.y})) return false;
    const auto parts = sim::chair_parts(world.chair_shape, {chairs[i].name, p});
    const UprightSolid mine = chair_footprint(world.chair_shape, p);
    for (const auto& part : parts) {
      const auto s = sim::solid_of(part);
      for (const auto& f : fixed)
        if (sim::overlaps(s, f)) return false;
    }
    for (std::size_t j = 0; j < chairs.size(); ++j) {
      if (j == i || !sim::overlaps(mine, chair_footprint(world.chair_shape, chairs[j].place))) continue;
      for (const auto& a : parts)
        for (const auto& b : sim::chair_parts(world.chair_shape, chairs[j]))
          if (sim::overlaps(sim::solid_of(a), sim::solid_of(b))) return false;
    }
    return true;
  }

  /// Whether chair `i` at `p` stands on the open floor: not under any
  /// furniture, `kChairGap` from the other chairs.
  bool on_open_floor(std::size_t i, const sim::Pose2& p, const std::vector<sim::Chair>& chairs) const {
    UprightSolid mine = chair_footprint(world.chair_shape, p);
    mine.z_hi = kRobotBodyTop;
    for (const auto& f : obstacles)
      if (sim::overlaps(mine, f)) return false;
    for (std::size_t j = 0; j < chairs.size(); ++j)
      if (j != i && sim::overlaps(mine, chair_footprint(world.chair_shape, chairs[j].place), kChairGap)) return false;
    return chair_fits(i, p, chairs);
  }

  FloorGrid grid_with(const std::vector<sim::Chair>& chairs) const {
    FloorGrid g = fixed_grid;
    for (const auto& c : chairs)
      for (const auto& part : sim::chair_parts(world.chair_shape, c)) {
        const auto s = sim::solid_of(part);
        if (s.z_lo < kRobotBodyTop) g.carve(s);
      }
    return g;
  }

  /// Whether a jar at its place meets no fixture or chair (as the loader
  /// sees it) and no box, and is within the arm's reach of the floor.
  bool jar_fits(const sim::Jar& jar, const std::vector<sim::Chair>& chairs, const std::vector<sim::Box>& boxes,
                const StandingFloor& floor) const {
    UprightSolid s = sim::solid_of(jar);
    s.z_lo += kBaseTolerance;
    for (const auto& f : fixed)
      if (sim::overlaps(s, f)) return false;
    for (const auto& c : chairs)
      for (const auto& part : sim::chair_parts(world.chair_shape, c))
        if (sim::overlaps(s, sim::solid_of(part))) return false;
    for (const auto& b : boxes)
      if (sim::overlaps(s, sim::solid_of(b), kJarBoxGap)) return false;
    return floor.within(jar.base.head<2>(), reach.at(jar.base.z() + jar.height / 2));
  }

  /// Whether the table has room for every jar, `kJarSpacing` apart, clear
  /// of the boxes on it and within reach of the floor (found greedily).
  bool table_has_room(const std::vector<sim::Box>& boxes, const StandingFloor& floor) const {
    double r = 0, h = 0;
    for (const auto& j : world.jars) r = std::max(r, j.radius), h = std::max(h, j.height);
    const double arm = reach.at(table.z_hi + h / 2);
    const double hx = table.half.x() - r - kEdgeMargin, hy = table.half.y() - r - kEdgeMargin;
    if (hx < 0 || hy < 0) return world.jars.empty();
    std::vector<Eigen::Vector2d> chosen;
    for (double y = -hy; y <= hy + 1e-9 && chosen.size() < world.jars.size(); y += kPlaceStep)
      for (double x = -hx; x <= hx + 1e-9 && chosen.size() < world.jars.size(); x += kPlaceStep) {
        const Eigen::Vector2d p = table.centre + rotate(table.yaw, {x, y});
        bool free = floor.within(p, arm);
        for (const auto& b : boxes) free = free && sim::horizontal_distance(sim::solid_of(b), p) >= r + kPlaceClearance;
        for (const auto& c : chosen) free = free && (c - p).norm() >= kJarSpacing;
        if (free) chosen.push_back(p);
      }
    return chosen.size() == world.jars.size();
  }
};

VariantGenerator::VariantGenerator(const std::string& base_yaml, const std::string& base_name,
                                   const robot::RobotDescription& robot)
    : impl_(std::make_unique<const Impl>(base_yaml, base_name, robot)) {}
VariantGenerator::~VariantGenerator() = default;
VariantGenerator::VariantGenerator(VariantGenerator&&) noexcept = default;
VariantGenerator& VariantGenerator::operator=(VariantGenerator&&) noexcept = default;

const sim::World& VariantGenerator::base() const { return impl_->world; }
const ArmReach& VariantGenerator::reach() const { return impl_->reach; }
double VariantGenerator::footprint_radius() const { return impl_->radius; }

Variant VariantGenerator::generate(int level, std::uint64_t seed, int max_attempts) const {
  return impl_->generate(level, seed, max_attempts);
}

Variant VariantGenerator::Impl::generate(int level, std::uint64_t seed, int max_attempts) const {
  if (level < 1 || level > 3) throw std::invalid_argument(fmt::format("tiago_variants: level {} is not 1, 2 or 3", level));
  const Impl& base = *this;
  const sim::World& w = world;
  const double r = radius;
  Rng rng(level, seed);

  // One draw; nullopt when a step found nothing in its tries.
  auto draw = [&]() -> std::optional<Draft> {
    Draft d;
    d.chairs = w.chairs;
    d.jars = w.jars;

    // Chairs: one or two moved anywhere (from level 2), the others nudged.
    std::vector<std::size_t> moved;
    if (level >= 2 && !d.chairs.empty()) {
      const std::size_t n = std::min(d.chairs.size(), 1 + rng.below(2));
      while (moved.size() < n) {
        const std::size_t k = rng.below(d.chairs.size());
        if (std::find(moved.begin(), moved.end(), k) == moved.end()) moved.push_back(k);
      }
    }
    for (std::size_t i = 0; i < d.chairs.size(); ++i) {
      if (std::find(moved.begin(), moved.end(), i) != moved.end()) continue;
      const sim::Pose2 stock_place = w.chairs[i].place;
      bool placed = false;
      for (int t = 0; t < kChairTries && !placed; ++t) {
        const double rho = kChairShift * std::sqrt(rng.uniform()), phi = rng.uniform(-kPi, kPi);
        const double turn = rng.uniform(-kChairTurn, kChairTurn);
        const sim::Pose2 p{q4(stock_place.x + rho * std::cos(phi)), q4(stock_place.y + rho * std::sin(phi)),
                           q4(stock_place.yaw + turn)};
        if (std::hypot(p.x - stock_place.x, p.y - stock_place.y) > kChairShift ||
            std::abs(p.yaw - stock_place.yaw) > kChairTurn || !base.chair_fits(i, p, d.chairs))
          continue;
        d.chairs[i].place = p;
        placed = true;
      }
      if (!placed) return std::nullopt;
    }
    for (std::size_t i : moved) {
      bool placed = false;
      for (int t = 0; t < kMoveTries && !placed; ++t) {
        const sim::Pose2 p{q4(rng.uniform(w.min.x(), w.max.x())), q4(rng.uniform(w.min.y(), w.max.y())),
                           q4(rng.uniform(-kPi, kPi))};
        if (!base.on_open_floor(i, p, d.chairs)) continue;
        d.chairs[i].place = p;
        placed = true;
      }
      if (!placed) return std::nullopt;
    }

    // Boxes on the table (level 2 on): copies of the base's boxes.
    if (level >= 2 && !w.boxes.empty()) {
      const std::size_t n = rng.below(3);
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t tmpl = rng.below(w.boxes.size());
        sim::Box b = w.boxes[tmpl];
        bool placed = false;
        for (int t = 0; t < kBoxTries && !placed; ++t) {
          b.yaw = q4(rng.uniform(-kPi, kPi));
          const double rel = b.yaw - base.table.yaw;
          const double ex = std::abs(std::cos(rel)) * b.size.x() / 2 + std::abs(std::sin(rel)) * b.size.y() / 2;
          const double ey = std::abs(std::sin(rel)) * b.size.x() / 2 + std::abs(std::cos(rel)) * b.size.y() / 2;
          const double hx = base.table.half.x() - ex - kTableBoxMargin, hy = base.table.half.y() - ey - kTableBoxMargin;
          const double ux = rng.uniform(-1, 1), uy = rng.uniform(-1, 1);
          if (hx < 0 || hy < 0) continue;
          const Eigen::Vector2d p = base.table.centre + rotate(base.table.yaw, {ux * hx, uy * hy});
          b.base = {q4(p.x()), q4(p.y()), q4(base.table.z_hi - kSink)};
          const Eigen::Vector2d local = rotate(-base.table.yaw, b.base.head<2>() - base.table.centre);
          if (std::abs(local.x()) > hx || std::abs(local.y()) > hy) continue;
          UprightSolid s = sim::solid_of(b);
          s.z_lo += kBaseTolerance;
          bool free = true;
          for (const auto& f : base.fixed) free = free && !sim::overlaps(s, f);
          for (const auto& o : d.table_boxes) free = free && !sim::overlaps(s, sim::solid_of(o), kTableBoxGap);
          placed = free;
        }
        if (!placed) return std::nullopt;
        d.table_boxes.push_back(b);
        d.box_template.push_back(tmpl);
      }
    }
    std::vector<sim::Box> boxes = w.boxes;
    boxes.insert(boxes.end(), d.table_boxes.begin(), d.table_boxes.end());

    // The floor the robot can cover with these chairs.
    const FloorGrid grid = base.grid_with(d.chairs);
    const Components parts(grid, r + kStepMargin);
    const StandingFloor floor(grid, parts, parts.largest());
    if (floor.cells == 0) return std::nullopt;

    // Jars: on the east worktop, or on any worktop at level 3.
    for (std::size_t i = 0; i < d.jars.size(); ++i) {
      sim::Jar& jar = d.jars[i];
      bool placed = false;
      for (int t = 0; t < kJarTries && !placed; ++t) {
        const std::string& top_name = w.worktops[level >= 3 ? rng.below(w.worktops.size()) : 0];
        const UprightSolid top = sim::solid_of(w.fixture(top_name));
        const double margin = jar.radius + kEdgeMargin;
        const double hx = top.half.x() - margin, hy = top.half.y() - margin;
        const double ux = rng.uniform(-1, 1), uy = rng.uniform(-1, 1);
        jar.yaw = q4(rng.uniform(-kPi, kPi));
        if (hx < 0 || hy < 0) continue;
        const Eigen::Vector2d p = top.centre + rotate(top.yaw, {ux * hx, uy * hy});
        jar.base = {q4(p.x()), q4(p.y()), q4(top.z_hi - kSink)};
        const Eigen::Vector2d local = rotate(-top.yaw, jar.base.head<2>() - top.centre);
        if (std::abs(local.x()) > hx || std::abs(local.y()) > hy) continue;
        bool apart = true;
        for (std::size_t k = 0; k < i; ++k) apart = apart && (d.jars[k].base - jar.base).head<2>().norm() >= kJarSpacing;
        placed = apart && base.jar_fits(jar, d.chairs, boxes, floor);
      }
      if (!placed) return std::nullopt;
    }
    if (!base.table_has_room(d.table_boxes, floor)) return std::nullopt;

    // The start: anywhere with the clearance, in the same part of the floor.
    std::vector<std::size_t> starts;
    for (std::size_t k = 0; k < grid.size(); ++k)
      if (floor.in[k] && grid.clearance[k] >= r + kStartClearance + kHalfDiagonal) starts.push_back(k);
    if (starts.empty()) return std::nullopt;
    {
      const Eigen::Vector2d c = grid.centre(starts[rng.below(starts.size())]);
      const double dx = rng.uniform(-kCell / 2, kCell / 2), dy = rng.uniform(-kCell / 2, kCell / 2);
      d.start = {q4(c.x() + dx), q4(c.y() + dy), q4(rng.uniform(-kPi, kPi))};
      const Eigen::Vector2d at(d.start.x, d.start.y);
      for (const auto& s : base.obstacles)
        if (sim::horizontal_distance(s, at) < r + kStartClearance) return std::nullopt;
      for (const auto& c : d.chairs)
        for (const auto& part : sim::chair_parts(w.chair_shape, c))
          if (sim::solid_of(part).z_lo < kRobotBodyTop &&
              sim::horizontal_distance(sim::solid_of(part), at) < r + kStartClearance)
            return std::nullopt;
    }

    // Level 3: a chair pushed across the floor during the run.
    if (level >= 3) {
      if (d.chairs.empty()) throw std::runtime_error("tiago_variants: level 3 pushes a chair, and the base has none");
      const Eigen::Vector2d start(d.start.x, d.start.y);
      bool found = false;
      for (int t = 0; t < kMotionTries && !found; ++t) {
        const std::size_t c = rng.below(d.chairs.size());
        const sim::Pose2 from = d.chairs[c].place;
        sim::Motion m{d.chairs[c].name, std::round(rng.uniform(10, 60) * 100) / 100,
                      std::round(rng.uniform(0.5, 1.0) * 1000) / 1000, {}};
        const double length = rng.uniform(1.001, 1.999);
        const bool two = rng.below(2) == 1;
        const double split = two ? rng.uniform(0.3, 0.7) : 1.0;
        const double heading = rng.uniform(-kPi, kPi), turn = rng.uniform(-kPi / 2, kPi / 2);
        m.path.emplace_back(from.x, from.y);
        const Eigen::Vector2d a = m.path[0] + split * length * Eigen::Vector2d(std::cos(heading), std::sin(heading));
        m.path.emplace_back(q4(a.x()), q4(a.y()));
        if (two) {
          const Eigen::Vector2d b =
              m.path[1] + (1 - split) * length * Eigen::Vector2d(std::cos(heading + turn), std::sin(heading + turn));
          m.path.emplace_back(q4(b.x()), q4(b.y()));
        }
        double travelled = 0;
        bool clear = true;
        for (std::size_t s = 0; s + 1 < m.path.size() && clear; ++s) {
          const Eigen::Vector2d seg = m.path[s + 1] - m.path[s];
          travelled += seg.norm();
          const int steps = std::max(1, static_cast<int>(std::ceil(seg.norm() / kMotionStep)));
          for (int k = 0; k <= steps && clear; ++k) {
            const Eigen::Vector2d p = m.path[s] + seg * (double(k) / steps);
            const sim::Pose2 pose{p.x(), p.y(), from.yaw};
            clear = base.chair_fits(c, pose, d.chairs) &&
                    sim::horizontal_distance(chair_footprint(w.chair_shape, pose), start) >= r + kMotionClearance;
          }
        }
        if (!clear || travelled < 1.0 || travelled > 2.0) continue;
        // Where the chair ends, the floor must still join the start to the
        // jars and the table.
        std::vector<sim::Chair> after = d.chairs;
        after[c].place = {m.path.back().x(), m.path.back().y(), from.yaw};
        const FloorGrid end_grid = base.grid_with(after);
        const Components end_parts(end_grid, r + kStepMargin);
        const auto start_cell = end_grid.cell_of(start);
        if (!start_cell || end_parts.label[*start_cell] < 0) continue;
        const StandingFloor end_floor(end_grid, end_parts, end_parts.label[*start_cell]);
        bool reachable = base.table_has_room(d.table_boxes, end_floor);
        for (const auto& jar : d.jars)
          reachable = reachable && end_floor.within(jar.base.head<2>(), reach.at(jar.base.z() + jar.height / 2));
        if (!reachable) continue;
        d.motion = std::move(m);
        found = true;
      }
      if (!found) return std::nullopt;
    }
    return d;
  };

  // The file: the base's YAML with the drawn nodes replaced.
  auto emit = [&](const Draft& d) {
    YAML::Node n = YAML::Clone(stock);
    n["name"] = fmt::format("{}_L{}_s{}", w.name, level, seed);
    YAML::Node start(YAML::NodeType::Map);
    start["x"] = text4(d.start.x);
    start["y"] = text4(d.start.y);
    start["yaw"] = text4(d.start.yaw);
    start.SetStyle(YAML::EmitterStyle::Flow);
    n["robot_start"] = start;
    for (std::size_t i = 0; i < d.chairs.size(); ++i) {
      YAML::Node place = n["chairs"]["places"][i];
      place["x"] = text4(d.chairs[i].place.x);
      place["y"] = text4(d.chairs[i].place.y);
      place["yaw"] = text4(d.chairs[i].place.yaw);
    }
    auto position = [](const Eigen::Vector3d& p) {
      YAML::Node v(YAML::NodeType::Sequence);
      for (int k = 0; k < 3; ++k) v.push_back(text4(p[k]));
      v.SetStyle(YAML::EmitterStyle::Flow);
      return v;
    };
    for (std::size_t i = 0; i < d.jars.size(); ++i) {
      YAML::Node jar = n["jars"][i];
      jar["position"] = position(d.jars[i].base);
      jar["yaw"] = text4(d.jars[i].yaw);
    }
    std::set<std::string> names;
    for (const auto& j : w.jars) names.insert(j.name);
    for (const auto& b : w.boxes) names.insert(b.name);
    int serial = 0;
    for (std::size_t i = 0; i < d.table_boxes.size(); ++i) {
      std::string name;
      do name = fmt::format("table_box_{}", ++serial);
      while (names.count(name));
      names.insert(name);
      YAML::Node box = YAML::Clone(stock["boxes"][d.box_template[i]]);
      box["name"] = name;
      box["position"] = position(d.table_boxes[i].base);
      box["yaw"] = text4(d.table_boxes[i].yaw);
      n["boxes"].push_back(box);
    }
    if (d.motion) {
      YAML::Node m(YAML::NodeType::Map);
      m["object"] = d.motion->object;
      m["start"] = fmt::format("{:.2f}", d.motion->start_s);
      m["speed"] = fmt::format("{:.3f}", d.motion->speed_mps);
      YAML::Node path(YAML::NodeType::Sequence);
      for (const auto& p : d.motion->path) {
        YAML::Node point(YAML::NodeType::Sequence);
        point.push_back(text4(p.x()));
        point.push_back(text4(p.y()));
        path.push_back(point);
      }
      m["path"] = path;
      m.SetStyle(YAML::EmitterStyle::Flow);
      YAML::Node motions(YAML::NodeType::Sequence);
      motions.push_back(m);
      n["motions"] = motions;
    }
    n["sensor_noise"] = level >= 2;
    YAML::Emitter out;
    out << n;
    return fmt::format(
        "# Kitchen variant at level {}, seed {}: made by tiago_variants (tests/eval/variants.cpp) from\n"
        "# {}. The same level and seed give the same file. Ground truth: robot\n"
        "# services never read it.\n{}\n",
        level, seed, std::filesystem::path(base_name).filename().string(), out.c_str());
  };

  for (int attempt = 1; attempt <= max_attempts; ++attempt) {
    const auto d = draw();
    if (!d) continue;
    std::string text = emit(*d);
    try {
      const auto world = sim::parse_world(text, fmt::format("{} level {} seed {}", base_name, level, seed));
      sim::validate_robot_start(world, r, kRobotBodyTop);
    } catch (const config::ConfigError&) {
      continue;  // the loader has the last word: redraw
    }
    return {std::move(text), attempt};
  }
  throw std::runtime_error(fmt::format("tiago_variants: no valid level {} world for seed {} in {} draws", level, seed,
                                       max_attempts));
}

}  // namespace tiago::eval
