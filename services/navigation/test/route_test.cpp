#include "services/navigation/route.hpp"

#include "common/config.hpp"
#include "services/planning/planner.hpp"
#include "tests/eval/world_raster.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace tiago::navigation {
namespace {

TEST(Route, TheExplorationRouteIsDrivableOnAPerfectMapOfTheKitchen) {
  const auto route = load_route(TIAGO_SOURCE_DIR "/deploy/config/exploration.yaml");
  const auto cs = eval::perfect_cspace(sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"));
  planning::Planner planner;
  Eigen::Vector2d at(0, 0);
  for (std::size_t i = 0; i < route.steps.size(); ++i) {
    const auto& s = route.steps[i];
    if (s.to.empty()) continue;
    const Eigen::Vector2d goal(s.to[0], s.to[1]);
    EXPECT_TRUE(planner.config().astar.traversability.free(cs, goal)) << "step " << i + 1 << " is not free";
    const auto out = planner.plan(cs, {at, goal});
    EXPECT_EQ(out.error, planning::PlanError::kOk) << "step " << i + 1 << ": " << out.message;
    at = goal;
  }
}

TEST(Route, AStepIsAGoalOrATurnAndABadOneIsNamed) {
  const auto path = std::filesystem::temp_directory_path() / ("route_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << "steps:\n  - {to: [1, 2]}\n  - {turn: 1.5}\n  - {to: [1]}\n";
  try {
    load_route(path.string());
    ADD_FAILURE() << "a one-number goal was accepted";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "steps[2]");
  }
  std::ofstream(path) << "steps:\n  - {to: [1, 2, 0.5]}\n  - {turn: 1.5}\n";
  EXPECT_EQ(load_route(path.string()).steps.size(), 2u);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace tiago::navigation
