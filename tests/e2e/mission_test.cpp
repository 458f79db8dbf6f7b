// The whole mission end to end, as the README runs it: deploy/compose.sh
// mission starts the simulator and the six services, tiago_bt runs
// three_jars.xml, and the judge (tiago_evaluate, from ground truth) says
// whether the three jars stand upright and apart on the table.
#include "tests/support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#ifndef TIAGO_SOURCE_DIR
#error "TIAGO_SOURCE_DIR and TIAGO_BUILD_DIR must be defined"
#endif

namespace tiago {
namespace {

using namespace std::chrono_literals;

TEST(Mission, ThreeJarsEndUprightOnTheTableWithoutTouchingAnything) {
  const auto run = std::filesystem::temp_directory_path() / ("mission_" + std::to_string(::getpid()));
  std::filesystem::remove_all(run);
  auto env = test::dds_env(test::test_domain(62), "info");
  env["TIAGO_BUILD_DIR"] = TIAGO_BUILD_DIR;
  const auto log = test::temp_log("mission");
  test::ChildProcess compose({"/bin/bash", TIAGO_SOURCE_DIR "/deploy/compose.sh", "mission",
                              TIAGO_SOURCE_DIR "/services/bt/trees/three_jars.xml", "--out", run.string(),
                              "--timeout", "500"},
                             env, log);
  EXPECT_EQ(compose.wait(540s), std::optional<int>(0)) << test::read_file(log);
  std::ifstream f(run / "result.json");
  ASSERT_TRUE(f) << "no result.json\n" << test::read_file(log);
  const auto result = nlohmann::json::parse(f);
  std::cout << "FIGURE mission_sim_time_s " << result["sim_time_s"] << " s\nFIGURE mission_wall_time_s "
            << result["wall_time_s"] << " s\nFIGURE mission_distance_m " << result["distance_driven_m"] << " m\n";
  EXPECT_TRUE(result["success"].get<bool>()) << result.dump(2);
  EXPECT_EQ(result["jars_placed"].get<int>(), 3);
  EXPECT_EQ(result["collisions"].get<int>(), 0) << test::read_file((run / "sim.log").string());
  for (const auto& jar : result["jars"]) EXPECT_LT(jar["tilt_deg"].get<double>(), 10) << jar.dump();
  for (const char* picture : {"top_down_end.png", "head_camera_end.png", "map.yaml"})
    EXPECT_TRUE(std::filesystem::exists(run / picture)) << picture;
  if (!HasFailure()) std::filesystem::remove_all(run);
}

}  // namespace
}  // namespace tiago
