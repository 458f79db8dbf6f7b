#include "tests/eval/variants.hpp"

#include "common/config.hpp"
#include "tests/eval/world_raster.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

namespace tiago::eval {
namespace {

constexpr double kEps = 1e-9;
constexpr double kPi = 3.14159265358979323846;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const VariantGenerator& generator() {
  static const VariantGenerator g(read(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"), "deploy/worlds/kitchen.yaml",
                                  robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"));
  return g;
}

/// Where `p` lies in a box solid's frame.
Eigen::Vector2d local(const sim::UprightSolid& s, const Eigen::Vector2d& p) {
  return Eigen::Rotation2Dd(-s.yaw) * (p - s.centre);
}

/// The clearance of a point from the fixtures the robot's body meets.
double clearance(const sim::World& w, const Eigen::Vector2d& p) {
  double d = INFINITY;
  for (const auto& f : w.fixtures) {
    const auto s = sim::solid_of(f);
    if (s.z_lo < kRobotBodyTop) d = std::min(d, sim::horizontal_distance(s, p));
  }
  return d;
}

double path_length(const sim::Motion& m) {
  double l = 0;
  for (std::size_t i = 0; i + 1 < m.path.size(); ++i) l += (m.path[i + 1] - m.path[i]).norm();
  return l;
}

/// Counts over many worlds of a level, for the checks that some draws do
/// what the level allows.
struct Tally {
  std::map<std::size_t, int> table_boxes;  ///< boxes on the table -> worlds
  std::map<int, int> chairs_moved;         ///< chairs beyond the nudge -> worlds
  int jars_off_east{0};                    ///< jars on another worktop than the first
  int max_attempts{0};
  long attempts{0};
};

/// Checks one generated world against its level's ranges.
void check(int level, std::uint64_t seed, const Variant& v, Tally& tally) {
  SCOPED_TRACE(::testing::Message() << "level " << level << " seed " << seed);
  const auto& g = generator();
  const sim::World& stock = g.base();
  const double r = g.footprint_radius();
  tally.attempts += v.attempts;
  tally.max_attempts = std::max(tally.max_attempts, v.attempts);
  sim::World w;
  try {
    w = sim::parse_world(v.yaml, "variant.yaml");
    sim::validate_robot_start(w, r, kRobotBodyTop);
  } catch (const config::ConfigError& e) {
    FAIL() << "the loader rejects the variant: " << e.what();
  }
  EXPECT_NE(v.yaml.find(fmt::format("at level {}, seed {}:", level, seed)), std::string::npos) << "the header";
  EXPECT_EQ(w.sensor_noise, level >= 2);

  // Jars: on the east worktop (any worktop at level 3), 0.06 m inside its
  // edges, standing on its top, 0.15 m apart.
  ASSERT_EQ(w.jars.size(), stock.jars.size());
  for (std::size_t i = 0; i < w.jars.size(); ++i) {
    const auto& jar = w.jars[i];
    EXPECT_EQ(jar.name, stock.jars[i].name);
    std::string on;
    for (const auto& name : w.worktops) {
      const auto top = sim::solid_of(w.fixture(name));
      const Eigen::Vector2d p = local(top, jar.base.head<2>());
      const double margin = jar.radius + 0.06;
      if (std::abs(p.x()) <= top.half.x() - margin + kEps && std::abs(p.y()) <= top.half.y() - margin + kEps &&
          std::abs(jar.base.z() - top.z_hi) <= 0.002)
        on = name;
    }
    EXPECT_FALSE(on.empty()) << jar.name << " is on no worktop, 0.06 m inside its edges";
    if (level < 3) {
      EXPECT_EQ(on, w.worktops[0]) << jar.name;
    }
    if (!on.empty() && on != w.worktops[0]) ++tally.jars_off_east;
    for (std::size_t k = 0; k < i; ++k)
      EXPECT_GE((w.jars[k].base - jar.base).head<2>().norm(), 0.15 - kEps) << jar.name << " and " << w.jars[k].name;
  }

  // The robot: 0.2 m clear round its footprint.
  EXPECT_GE(clearance(w, {w.robot_start.x, w.robot_start.y}), r + 0.2 - kEps);
  EXPECT_LE(std::abs(w.robot_start.yaw), kPi + kEps);

  // Chairs: nudged up to 0.10 m and 20 degrees; from level 2 one or two
  // anywhere on the open floor (not under the furniture).
  ASSERT_EQ(w.chairs.size(), stock.chairs.size());
  int moved = 0;
  for (std::size_t i = 0; i < w.chairs.size(); ++i) {
    const auto& a = w.chairs[i].place;
    const auto& b = stock.chairs[i].place;
    EXPECT_EQ(w.chairs[i].name, stock.chairs[i].name);
    if (std::hypot(a.x - b.x, a.y - b.y) <= 0.10 + kEps && std::abs(a.yaw - b.yaw) <= 20 * kPi / 180 + kEps) continue;
    ++moved;
    const sim::UprightSolid seat{sim::UprightSolid::Kind::kBox, {a.x, a.y}, w.chair_shape.seat_size.head<2>() / 2,
                                 a.yaw, 0, kRobotBodyTop};
    for (const auto& f : w.fixtures) {
      if (f.name.rfind("chair_", 0) == 0) continue;
      EXPECT_FALSE(sim::overlaps(seat, sim::solid_of(f))) << w.chairs[i].name << " moved under " << f.name;
    }
  }
  if (level == 1) {
    EXPECT_EQ(moved, 0);
  }
  EXPECT_LE(moved, 2);
  ++tally.chairs_moved[moved];

  // Boxes: the stock ones unmoved; from level 2 up to two more standing on
  // the table, inside its edges, with new names.
  ASSERT_GE(w.boxes.size(), stock.boxes.size());
  for (std::size_t i = 0; i < stock.boxes.size(); ++i) {
    EXPECT_EQ(w.boxes[i].name, stock.boxes[i].name);
    EXPECT_TRUE(w.boxes[i].base.isApprox(stock.boxes[i].base)) << w.boxes[i].name;
  }
  const std::size_t extra = w.boxes.size() - stock.boxes.size();
  EXPECT_LE(extra, level >= 2 ? 2u : 0u);
  ++tally.table_boxes[extra];
  const auto table = sim::solid_of(w.fixture(w.placement_surface));
  std::set<std::string> names;
  for (const auto& b : w.boxes) EXPECT_TRUE(names.insert(b.name).second) << "two objects named " << b.name;
  for (const auto& j : w.jars) EXPECT_TRUE(names.insert(j.name).second) << "two objects named " << j.name;
  for (std::size_t i = stock.boxes.size(); i < w.boxes.size(); ++i) {
    const auto& b = w.boxes[i];
    EXPECT_NEAR(b.base.z(), table.z_hi, 0.002) << b.name << " stands on the table top";
    const auto s = sim::solid_of(b);
    const Eigen::Rotation2Dd R(s.yaw);
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0}) {
        const Eigen::Vector2d corner = local(table, s.centre + R * Eigen::Vector2d(sx * s.half.x(), sy * s.half.y()));
        EXPECT_LE(std::abs(corner.x()), table.half.x() - 0.05 + kEps) << b.name;
        EXPECT_LE(std::abs(corner.y()), table.half.y() - 0.05 + kEps) << b.name;
      }
  }

  // Motions: one at level 3, a chair pushed 1-2 m at 0.5-1.0 m/s from a
  // time in [10, 60] s.
  if (level < 3) {
    EXPECT_TRUE(w.motions.empty());
    return;
  }
  ASSERT_EQ(w.motions.size(), 1u);
  const auto& m = w.motions[0];
  const auto chair = std::find_if(w.chairs.begin(), w.chairs.end(), [&](const sim::Chair& c) { return c.name == m.object; });
  ASSERT_NE(chair, w.chairs.end());
  EXPECT_GE(m.speed_mps, 0.5);
  EXPECT_LE(m.speed_mps, 1.0);
  EXPECT_GE(m.start_s, 10.0);
  EXPECT_LE(m.start_s, 60.0);
  EXPECT_GE(path_length(m), 1.0);
  EXPECT_LE(path_length(m), 2.0);
  EXPECT_TRUE(m.path.front().isApprox(Eigen::Vector2d(chair->place.x, chair->place.y)));
}

/// Generates seeds [first, first + count) of a level and checks each.
Tally check_level(int level, std::uint64_t first, int count) {
  Tally tally;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < count; ++i) {
    const std::uint64_t seed = first + static_cast<std::uint64_t>(i);
    Variant v;
    try {
      v = generator().generate(level, seed);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "level " << level << " seed " << seed << ": " << e.what();
      continue;
    }
    check(level, seed, v, tally);
    if (::testing::Test::HasFailure()) break;  // one world's failures are enough to read
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "level " << level << ": " << count << " worlds in " << s << " s, " << double(tally.attempts) / count
            << " draws a world on average, at most " << tally.max_attempts << "\n";
  return tally;
}

TEST(Variants, TheSameSeedGivesTheSameBytes) {
  const VariantGenerator other(read(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"), "/elsewhere/kitchen.yaml",
                               robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"));
  for (int level = 1; level <= 3; ++level)
    for (std::uint64_t seed : {0ull, 1ull, 42ull, 123456789ull}) {
      const auto a = generator().generate(level, seed);
      const auto b = generator().generate(level, seed);
      const auto c = other.generate(level, seed);
      EXPECT_EQ(a.yaml, b.yaml) << "level " << level << " seed " << seed;
      EXPECT_EQ(a.yaml, c.yaml) << "another generator, the base elsewhere: level " << level << " seed " << seed;
      EXPECT_EQ(a.attempts, b.attempts);
    }
}

TEST(Variants, DifferentSeedsAndLevelsGiveDifferentFiles) {
  std::set<std::string> seen;
  for (int level = 1; level <= 3; ++level)
    for (std::uint64_t seed = 1; seed <= 20; ++seed)
      EXPECT_TRUE(seen.insert(generator().generate(level, seed).yaml).second) << "level " << level << " seed " << seed;
}

TEST(Variants, KeepsTheRestOfTheBase) {
  const sim::World w = sim::parse_world(generator().generate(2, 5).yaml);
  const sim::World& stock = generator().base();
  EXPECT_EQ(w.name, "kitchen_L2_s5");
  EXPECT_EQ(w.worktops, stock.worktops);
  EXPECT_EQ(w.placement_surface, stock.placement_surface);
  ASSERT_EQ(w.fixtures.size(), stock.fixtures.size());
  for (std::size_t i = 0; i < w.fixtures.size(); ++i) {
    EXPECT_EQ(w.fixtures[i].name, stock.fixtures[i].name);
    if (w.fixtures[i].name.rfind("chair_", 0) == 0) continue;
    EXPECT_TRUE(w.fixtures[i].pose.isApprox(stock.fixtures[i].pose)) << w.fixtures[i].name;
  }
  for (std::size_t i = 0; i < stock.jars.size(); ++i) {
    EXPECT_EQ(w.jars[i].label, stock.jars[i].label);
    EXPECT_EQ(w.jars[i].mass, stock.jars[i].mass);
  }
}

TEST(Variants, RejectsABadLevelAndABaseWithoutWorktops) {
  EXPECT_THROW(generator().generate(0, 1), std::invalid_argument);
  EXPECT_THROW(generator().generate(4, 1), std::invalid_argument);
  YAML::Node base = YAML::Load(read(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"));
  base.remove("worktops");
  YAML::Emitter e;
  e << base;
  try {
    VariantGenerator g(e.c_str(), "base.yaml", robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"));
    FAIL() << "a base without worktops";
  } catch (const config::ConfigError& err) {
    EXPECT_EQ(err.key(), "worktops");
  }
}

TEST(ArmReach, ReachesAboutAMetreAtTheWorktopsAndNothingOnTheFloor) {
  const auto& reach = generator().reach();
  for (double z : {0.3, 0.5, 0.7, 0.8, 0.95, 1.1, 1.3}) std::cout << "reach at " << z << " m: " << reach.at(z) << " m\n";
  // The stock kitchen's reach_side pose holds the grasp point 0.97 m out
  // at 0.81 m (deploy/robots/tiago.yaml); sampling finds a little less.
  EXPECT_GT(reach.at(0.81), 0.85);
  EXPECT_LT(reach.max(), 1.2);
  EXPECT_GT(reach.at(0.95), 0.8) << "a jar on a worktop, grasped at half its height";
  EXPECT_EQ(reach.at(-0.1), 0);
  EXPECT_EQ(reach.at(5.0), 0);
}

TEST(Variants, Level1ThousandSeeds) {
  const auto t = check_level(1, 1, 1000);
  EXPECT_EQ(t.chairs_moved.at(0), 1000);
}

TEST(Variants, Level2ThousandSeeds) {
  const auto t = check_level(2, 1, 1000);
  for (std::size_t boxes : {0u, 1u, 2u}) EXPECT_GT(t.table_boxes.count(boxes), 0u) << boxes << " boxes on the table";
  for (int moved : {1, 2}) EXPECT_GT(t.chairs_moved.count(moved), 0u) << moved << " chairs moved";
}

TEST(Variants, Level3ThousandSeeds) {
  const auto t = check_level(3, 1, 1000);
  EXPECT_GT(t.jars_off_east, 0) << "level 3 uses the other worktops too";
}

/// A check of the generator's floor with other means: the world cut at
/// several heights by world_raster, each obstacle cell grown by the
/// footprint, the start's part of the floor flooded by sides; every jar and
/// a point of the table must lie within the arm's reach of it.
TEST(Variants, TheFloorJoinsTheStartToTheJarsAndTheTable) {
  const double r = generator().footprint_radius();
  const auto& reach = generator().reach();
  for (int level = 1; level <= 3; ++level)
    for (std::uint64_t seed = 1; seed <= 15; ++seed) {
      SCOPED_TRACE(::testing::Message() << "level " << level << " seed " << seed);
      const sim::World w = sim::parse_world(generator().generate(level, seed).yaml);
      const auto info = grid::covering(w.min, w.max, 0.025);
      std::vector<char> occupied(info.size(), 0), blocked(info.size(), 0);
      for (double z : {0.05, 0.2, 0.35, 0.43, 0.6, 0.72, 0.8, 0.86, 1.0, 1.2, 1.5}) {
        const auto cut = rasterise(w, info, z);
        for (int k = 0; k < static_cast<int>(info.size()); ++k)
          if (cut[info.cell(k)] >= grid::kOccupied) occupied[static_cast<std::size_t>(k)] = 1;
      }
      const int grow = static_cast<int>(std::ceil(r / info.resolution));
      std::vector<grid::Cell> disc;
      for (int dy = -grow; dy <= grow; ++dy)
        for (int dx = -grow; dx <= grow; ++dx)
          if (std::hypot(dx, dy) * info.resolution < r) disc.push_back({dx, dy});
      for (int k = 0; k < static_cast<int>(info.size()); ++k) {
        if (!occupied[static_cast<std::size_t>(k)]) continue;
        const grid::Cell c = info.cell(k);
        for (const auto& d : disc) {
          const grid::Cell n{c.x + d.x, c.y + d.y};
          if (info.contains(n)) blocked[static_cast<std::size_t>(info.index(n))] = 1;
        }
      }
      const grid::Cell start = info.cell_of({w.robot_start.x, w.robot_start.y});
      ASSERT_FALSE(blocked[static_cast<std::size_t>(info.index(start))]) << "the start is blocked";
      std::vector<char> reached(info.size(), 0);
      std::deque<grid::Cell> todo{start};
      reached[static_cast<std::size_t>(info.index(start))] = 1;
      std::vector<Eigen::Vector2d> floor;
      while (!todo.empty()) {
        const grid::Cell c = todo.front();
        todo.pop_front();
        floor.push_back(info.centre(c));
        for (const grid::Cell n : {grid::Cell{c.x + 1, c.y}, {c.x - 1, c.y}, {c.x, c.y + 1}, {c.x, c.y - 1}}) {
          if (!info.contains(n)) continue;
          const auto i = static_cast<std::size_t>(info.index(n));
          if (blocked[i] || reached[i]) continue;
          reached[i] = 1;
          todo.push_back(n);
        }
      }
      auto near = [&](const Eigen::Vector2d& p, double arm) {
        for (const auto& f : floor)
          if ((f - p).norm() <= arm) return true;
        return false;
      };
      for (const auto& jar : w.jars)
        EXPECT_TRUE(near(jar.base.head<2>(), reach.at(jar.base.z() + jar.height / 2))) << jar.name;
      const auto table = sim::solid_of(w.fixture(w.placement_surface));
      bool table_reached = false;
      for (double x = -table.half.x() + 0.1; x <= table.half.x() - 0.1 && !table_reached; x += 0.05)
        for (double y = -table.half.y() + 0.1; y <= table.half.y() - 0.1 && !table_reached; y += 0.05)
          table_reached = near(table.centre + Eigen::Rotation2Dd(table.yaw) * Eigen::Vector2d(x, y),
                               reach.at(table.z_hi + 0.06));
      EXPECT_TRUE(table_reached);
    }
}

}  // namespace
}  // namespace tiago::eval
