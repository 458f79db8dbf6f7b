// bench_arm_motion: what the arm's collision checking costs, as the
// behaviour tree would pay it to rate candidate base poses. In the stock
// kitchen (the places file, the world's fixtures that cross the lidar's
// scan plane as the "map", the other jars and boxes as detections), the
// honey jar is planned for from a grid of base poses in front of the
// counter with plan_grasp and its checks; and the named-pose move from a
// lifted grasp back to tucked, carrying the jar; and, as the tree's
// PlaceSpot pays it, plan_place_from onto spots near the kitchen table's
// east edge from base poses east of them, carrying a jar from tucked; and
// the single check that RRT-Connect pays for every configuration, at
// seeded random configurations of the arm over that table.
// Figures on stdout as FIGURE lines (DESIGN.md).
#include "common/robot/kinematics.hpp"
#include "common/robot/robot_description.hpp"
#include "services/manipulation/task.hpp"
#include "simulator/world.hpp"
#include "tests/bench/stats.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

namespace {

using namespace tiago;
using namespace tiago::manipulation;
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return 1e3 * std::chrono::duration<double>(Clock::now() - t0).count(); }

/// The world's fixtures that cross z = 0.095 m, as occupied cells.
std::pair<grid::GridInfo, std::vector<std::int8_t>> lidar_map(const sim::World& w) {
  const auto info = grid::covering(w.min, w.max, 0.025);
  std::vector<std::int8_t> cells(info.size(), 0);
  for (const auto& f : w.fixtures) {
    if (std::abs(f.pose.translation().z() - 0.095) > f.size.z() / 2) continue;
    const Eigen::Isometry3d inv = f.pose.inverse();
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Eigen::Vector2d c = info.centre(info.cell(static_cast<int>(i)));
      const Eigen::Vector3d l = inv * Eigen::Vector3d(c.x(), c.y(), 0.095);
      if (std::abs(l.x()) <= f.size.x() / 2 && std::abs(l.y()) <= f.size.y() / 2) cells[i] = 100;
    }
  }
  return {info, cells};
}

}  // namespace

int main() {
  const auto world = sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  const robot::Kinematics k(robot::load_robot(robot::default_robot_file()));
  const IkSolver ik(k);
  const ArmModel model(k);
  const auto& honey = world.jars[0];
  std::vector<SceneObject> objects;
  for (std::size_t i = 1; i < world.jars.size(); ++i)
    objects.push_back({world.jars[i].label, world.jars[i].base.head<2>(), world.jars[i].radius,
                       world.jars[i].base.z() + world.jars[i].height});
  for (const auto& b : world.boxes)
    objects.push_back({b.name, b.base.head<2>(), b.size.head<2>().norm() / 2, b.base.z() + b.size.z()});
  const auto [info, cells] = lidar_map(world);
  const auto places = places::load_places(places::default_places_file());
  std::vector<double> scene_ms;
  for (int i = 0; i < 5; ++i) {
    const auto t0 = Clock::now();
    const ArmScene s(places, info, cells, objects);
    scene_ms.push_back(ms_since(t0));
  }
  const ArmScene scene(places, info, cells, objects);
  const Eigen::VectorXd tucked = k.with_pose("tucked", k.neutral());
  const Eigen::Vector3d centre = honey.base + Eigen::Vector3d(0, 0, honey.height / 2);
  const TaskConfig config;

  std::vector<double> checked_ms, unchecked_ms, free_ms, cost;
  int ok = 0, replanned = 0, total = 0;
  for (double dx = 0.52; dx <= 0.76; dx += 0.04)
    for (double dy = -0.20; dy <= 0.201; dy += 0.05)
      for (double dyaw : {-0.3, 0.0, 0.3}) {
        const double x = centre.x() - dx, y = centre.y() + dy;
        const double yaw = std::atan2(centre.y() - y, centre.x() - x) + dyaw;
        const Eigen::Vector3d in_base = k.base_link_in_world(x, y, yaw).inverse() * centre;
        const ArmChecker checker(model, scene, {x, y, yaw});
        const MotionChecks checks{checker};
        auto t0 = Clock::now();
        const auto plain = plan_grasp(ik, in_base, tucked, config);
        unchecked_ms.push_back(ms_since(t0));
        t0 = Clock::now();
        const auto plan = plan_grasp(ik, in_base, tucked, config, &checks);
        const double ms = ms_since(t0);
        checked_ms.push_back(ms);
        ++total;
        if (plan.error == TaskError::kOk) {
          ++ok;
          cost.push_back(plan.cost);
          if (plan.replanned.empty()) free_ms.push_back(ms);
          else ++replanned;
        }
        (void)plain;
      }
  // Back to tucked from the lifted grasp at the stock pose, carrying the jar.
  const double x = centre.x() - 0.62, y = centre.y();
  const Eigen::Vector3d in_base = k.base_link_in_world(x, y, 0).inverse() * centre;
  const ArmChecker checker(model, scene, {x, y, 0});
  const MotionChecks checks{checker};
  const auto grasp = plan_grasp(ik, in_base, tucked, config, &checks);
  double tuck_ms = NAN;
  std::size_t tuck_moves = 0;
  if (grasp.error == TaskError::kOk) {
    Eigen::VectorXd lifted;
    for (const auto& s : grasp.steps)
      if (s.kind == Step::Kind::kMove && s.name == "lift") lifted = s.target;
    const ArmChecker carrying = checker.holding(HeldObject{honey.radius, honey.height});
    const MotionChecks carry{carrying};
    const auto t0 = Clock::now();
    const auto tuck = plan_named_pose(k, "tucked", lifted, config, &carry);
    tuck_ms = ms_since(t0);
    tuck_moves = tuck.steps.size();
    fmt::print("tuck carrying the jar: {} ({} moves){}\n", to_string(tuck.error), tuck_moves,
               tuck.replanned.empty() ? "" : ", " + tuck.replanned.front());
  }
  // Places onto the table, from tucked, as PlaceSpot rates its spots.
  const auto& table = places.placement();
  const HeldObject held{honey.radius, honey.height, config.grasp_pitch};
  std::vector<double> place_ms;
  int placeable = 0;
  const auto place_t0 = Clock::now();
  for (double sy = table.lo().y() + 0.1; sy <= table.hi().y() - 0.1 + 1e-9; sy += 0.3)
    for (double sx : {table.hi().x() - 0.1, table.hi().x() - 0.3}) {
      const Eigen::Vector3d spot(sx, sy, table.height);
      for (double d : {0.55, 0.7})
        for (double dyaw : {-0.4, 0.0, 0.4}) {
          const double x = table.hi().x() + d, y = sy;
          const auto t0 = Clock::now();
          const auto plan = plan_place_from(ik, model, scene, {x, y, M_PI + dyaw}, spot, held, tucked, config);
          place_ms.push_back(ms_since(t0));
          placeable += plan.error == TaskError::kOk;
        }
    }
  const double place_total_ms = ms_since(place_t0);

  // One check at random configurations within the joint limits, the base
  // facing the table's east edge: the joint planner's workload.
  std::mt19937 rng(7);
  std::vector<Eigen::VectorXd> samples;
  for (int i = 0; i < 20000; ++i) {
    Eigen::VectorXd q = tucked;
    for (const auto& j : k.description().joints) {
      const int qi = k.joint_index(j.name);
      if (qi >= 0 && j.upper > j.lower) q[qi] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
    }
    samples.push_back(q);
  }
  const ArmChecker over_table(model, scene, {table.hi().x() + 0.6, (table.lo().y() + table.hi().y()) / 2, M_PI},
                              held);
  std::vector<double> check_us;
  int touching = 0;
  for (int round = 0; round < 5; ++round) {
    touching = 0;
    const auto t0 = Clock::now();
    for (const auto& q : samples) touching += !over_table.free(q);
    check_us.push_back(1e3 * ms_since(t0) / static_cast<double>(samples.size()));
  }
  fmt::print("{} base poses, {} with a plan ({} of them replanned round something)\n", total, ok, replanned);
  fmt::print("{} place plans onto {}, {} of them found\n", place_ms.size(), table.name, placeable);
  fmt::print("{} random configurations over {}, {} of them touching something\n", samples.size(), table.name,
             touching);
  fmt::print("FIGURE arm_scene_build_median_ms {:.2f} ms\n", stats::percentile(scene_ms, 0.5));
  fmt::print("FIGURE plan_grasp_unchecked_median_ms {:.3f} ms\n", stats::percentile(unchecked_ms, 0.5));
  fmt::print("FIGURE plan_grasp_checked_median_ms {:.3f} ms\n", stats::percentile(checked_ms, 0.5));
  fmt::print("FIGURE plan_grasp_checked_p95_ms {:.3f} ms\n", stats::percentile(checked_ms, 0.95));
  fmt::print("FIGURE plan_grasp_checked_max_ms {:.3f} ms\n", stats::percentile(checked_ms, 1.0));
  fmt::print("FIGURE plan_grasp_checked_straight_median_ms {:.3f} ms\n", stats::percentile(free_ms, 0.5));
  fmt::print("FIGURE plan_grasp_base_poses_ok {:.3f} fraction\n", total ? double(ok) / total : 0.0);
  fmt::print("FIGURE plan_grasp_cost_median {:.2f} rad\n", stats::percentile(cost, 0.5));
  fmt::print("FIGURE tuck_carrying_ms {:.3f} ms\n", tuck_ms);
  fmt::print("FIGURE plan_place_from_median_ms {:.3f} ms\n", stats::percentile(place_ms, 0.5));
  fmt::print("FIGURE plan_place_from_total_ms {:.1f} ms\n", place_total_ms);
  fmt::print("FIGURE arm_check_median_us {:.2f} us\n", stats::percentile(check_us, 0.5));
  return 0;
}
