// The mapping phase end to end, as the README runs it: deploy/compose.sh
// starts the simulator, mapping, planning and navigation, and tiago_route
// drives the exploration route. Checks the map against the world file
// (evaluation reads the ground truth; the robot never does), that the robot
// touched nothing, and that lockstep gives the same map twice.
#include "services/mapping/map_io.hpp"
#include "tests/eval/world_raster.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace tiago {
namespace {

using namespace std::chrono_literals;

/// Runs the route once; returns the run folder.
std::filesystem::path explore(int domain, const std::string& name) {
  const auto run = std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(run);
  auto env = test::dds_env(domain, "info");
  env["TIAGO_BUILD_DIR"] = TIAGO_BUILD_DIR;
  const auto log = test::temp_log(name);
  test::ChildProcess compose({"/bin/bash", TIAGO_SOURCE_DIR "/deploy/compose.sh", "--run", run.string(), "--timeout", "240",
                              "--sim-args", "--no-camera", "--", TIAGO_ROUTE,
                              TIAGO_SOURCE_DIR "/deploy/config/exploration.yaml"},
                             env, log);
  EXPECT_EQ(compose.wait(300s), std::optional<int>(0)) << test::read_file(log);
  return run;
}

TEST(Exploration, TheRouteMapsTheKitchenToTheTargetWithoutTouchingAnythingAndTheSameTwice) {
  const auto a = explore(test::test_domain(60), "explore_a");
  const auto b = explore(test::test_domain(61), "explore_b");
  const auto map = mapping::load_map(a / "map.yaml");
  const auto world = sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  const auto agreement = eval::compare(map, eval::rasterise(world, map.info, eval::kLidarHeight), {0, 0});
  std::cout << "map IoU " << agreement.iou << ", floor coverage " << agreement.coverage << "\n";
  EXPECT_GE(agreement.iou, 0.9) << "issue 4's target";
  EXPECT_GE(agreement.coverage, 0.85);
  // The simulator's last line: where the base ended and how often it hit something.
  auto last_pose = [](const std::filesystem::path& run) {
    const auto log = test::read_file((run / "sim.log").string());
    const auto at = log.find("the base ends at");
    return at == std::string::npos ? std::string("(none)") : log.substr(at, log.find('\n', at) - at);
  };
  for (const auto& run : {a, b}) EXPECT_NE(last_pose(run).find("after 0 collision(s)"), std::string::npos) << last_pose(run);
  EXPECT_EQ(last_pose(a), last_pose(b)) << "two lockstep runs ended in different places";
  for (const char* file : {"map.pgm", "map_cspace.pgm"}) {
    EXPECT_FALSE(test::read_file((a / file).string()).empty()) << file;
    EXPECT_EQ(test::read_file((a / file).string()), test::read_file((b / file).string()))
        << "two lockstep runs gave different " << file;
  }
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

}  // namespace
}  // namespace tiago
