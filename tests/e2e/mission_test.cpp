// The whole mission end to end, as the README runs it: deploy/compose.sh
// mission starts the simulator and the six services, tiago_bt runs
// three_jars.xml, and the judge (tiago_evaluate, from ground truth) says
// whether the three jars stand upright and apart on the table. And the
// mission's recovery: on a saved map, with a jar missing from the counter.
#include "common/grid/grid.hpp"
#include "services/mapping/map_io.hpp"
#include "tests/eval/world_raster.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <set>

namespace tiago {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kKitchen = TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml";
const std::string kThreeJars = TIAGO_SOURCE_DIR "/services/bt/trees/three_jars.xml";

/// deploy/compose.sh mission, as a user runs it: its exit code, and the
/// judge's result.json (null if there is none).
struct Mission {
  std::optional<int> exit_code;
  nlohmann::json result;
  std::string log;
};

Mission run_mission(int domain, const fs::path& run, std::vector<std::string> options,
                    const std::string& tree = kThreeJars) {
  auto env = test::dds_env(test::test_domain(domain), "info");
  env["TIAGO_BUILD_DIR"] = TIAGO_BUILD_DIR;
  const auto log = test::temp_log("mission_" + run.filename().string());
  std::vector<std::string> argv{"/bin/bash",     TIAGO_SOURCE_DIR "/deploy/compose.sh", "mission", tree,
                                "--out",         run.string(),
                                "--timeout",     "500"};
  argv.insert(argv.end(), options.begin(), options.end());
  test::ChildProcess compose(argv, env, log);
  Mission m;
  m.exit_code = compose.wait(540s);
  m.log = test::read_file(log);
  if (std::ifstream f(run / "result.json"); f) m.result = nlohmann::json::parse(f);
  return m;
}

/// The reasons the judge failed the run for (result.json's `failures`).
std::set<std::string> failure_reasons(const nlohmann::json& result) {
  std::set<std::string> out;
  for (const auto& f : result.value("failures", nlohmann::json::array())) out.insert(f["reason"].get<std::string>());
  return out;
}

/// What the judge says of contacts agrees with itself and with the
/// simulator's log: each contact listed with its part, and logged.
void expect_contacts_reported(const nlohmann::json& result, const fs::path& run) {
  const auto sim_log = test::read_file((run / "sim.log").string());
  ASSERT_TRUE(result.contains("contacts")) << result.dump(2);
  EXPECT_EQ(result["collisions"].get<std::size_t>(), result["contacts"].size()) << result.dump(2);
  for (const auto& c : result["contacts"])
    EXPECT_NE(sim_log.find(c["robot_part"].get<std::string>() + " touches " + c["other"].get<std::string>()),
              std::string::npos)
        << c.dump();
  EXPECT_EQ(failure_reasons(result).count("contact"), result["collisions"].get<int>() > 0 ? 1u : 0u);
  EXPECT_EQ(result["success"].get<bool>(), result["failures"].empty());
}

/// A perfect saved map of the world file `world`, written to `file`.
void save_perfect_map(const fs::path& world, const fs::path& file) {
  const auto kitchen = sim::load_world(world.string());
  mapping::save_map(eval::rasterise(kitchen, grid::covering(kitchen.min, kitchen.max, 0.025), eval::kLidarHeight),
                    file);
}

// The stock kitchen, explored from the start (no coordinates in the
// tree): the three jars upright on the table, no contact, nothing moved
// that should not, and the judge's verdict agrees with itself and with the
// simulator's log. The purple jar stands 0.49 m deep on the worktop
// behind a cereal box: the box is one track however much of it the camera
// sees, and a stand-point is found for it.
TEST(Mission, TheStockKitchenIsExploredAndEveryJarIsCarriedWithoutContact) {
  const auto run = fs::temp_directory_path() / ("mission_" + std::to_string(::getpid()));
  fs::remove_all(run);
  const auto mission = run_mission(62, run, {});
  ASSERT_FALSE(mission.result.is_null()) << "no result.json\n" << mission.log;
  const auto& result = mission.result;
  EXPECT_TRUE(result["success"].get<bool>()) << result.dump(2);
  EXPECT_EQ(mission.exit_code, std::optional<int>(0)) << mission.log;
  std::cout << "FIGURE mission_sim_time_s " << result["sim_time_s"] << " s\nFIGURE mission_wall_time_s "
            << result["wall_time_s"] << " s\nFIGURE mission_distance_m " << result["distance_driven_m"]
            << " m\nFIGURE mission_jars_placed " << result["jars_placed"] << "\nFIGURE mission_contacts "
            << result["collisions"] << "\nFIGURE mission_lower_bound_s " << result["lower_bound_s"]["total"]
            << " s (drive " << result["lower_bound_s"]["drive"] << ", joints " << result["lower_bound_s"]["joints"]
            << ")\n";
  EXPECT_GT(result["lower_bound_s"]["joints"].get<double>(), 1.0) << "the arm moved";
  EXPECT_LT(result["lower_bound_s"]["total"].get<double>(), result["sim_time_s"].get<double>());
  // Issue 14: no slower than the mission with the demo's coordinates
  // (simulated time, the same in every run).
  EXPECT_LE(result["sim_time_s"].get<double>(), 115.8);
  EXPECT_EQ(result["jars_placed"].get<int>(), 3) << result.dump(2);
  EXPECT_TRUE(result["contacts"].empty()) << result["contacts"].dump(2);
  expect_contacts_reported(result, run);
  int upright_on_table = 0;
  for (const auto& jar : result["jars"]) upright_on_table += jar["placed"].get<bool>() && jar["tilt_deg"].get<double>() < 10;
  EXPECT_EQ(upright_on_table, result["jars_placed"].get<int>()) << result.dump(2);
  const auto tree = test::read_file((run / "driver.log").string());
  EXPECT_NE(tree.find("explored in"), std::string::npos) << tree;
  EXPECT_EQ(tree.find("gave up on"), std::string::npos) << tree;
  EXPECT_NE(tree.find("tiago_bt: carried 3 of 3 targets"), std::string::npos) << tree;
  for (const char* picture : {"top_down_end.png", "head_camera_end.png", "map.yaml"})
    EXPECT_TRUE(fs::exists(run / picture)) << picture;
  // A camera snapshot of each jar's first detection.
  for (const std::string label : {"honey", "jam_red", "jam_purple"}) {
    bool found = false;
    for (const auto& e : fs::directory_iterator(run / "detections"))
      found = found || e.path().filename().string().find(label) != std::string::npos;
    EXPECT_TRUE(found) << "no snapshot of " << label << " in " << (run / "detections");
  }
  if (!HasFailure()) fs::remove_all(run);
}

// The purple jar is not on the counter. On a saved map the tree skips
// mapping, looks for the purple jar in vain, puts it off and carries the
// red jar after it all the same, looks for it once more, and gives it up;
// tiago_bt then exits non-zero (a target given up) and says so on its last
// line.
TEST(Mission, OnASavedMapAJarThatIsNotThereIsGivenUpAndTheNextOneIsCarried) {
  const auto run = fs::temp_directory_path() / ("mission_give_up_" + std::to_string(::getpid()));
  fs::remove_all(run);
  fs::create_directories(run);
  YAML::Node world = YAML::LoadFile(kKitchen);
  YAML::Node jars;
  for (const auto& jar : world["jars"])
    if (jar["label"].as<std::string>() != "jam_purple") jars.push_back(jar);
  ASSERT_EQ(jars.size(), 2u);
  world["jars"] = jars;
  const auto world_file = run / "world.yaml";
  std::ofstream(world_file) << world;
  // The saved map: a perfect one of the kitchen, as a good earlier run left.
  const auto map_file = run / "saved_map.yaml";
  save_perfect_map(world_file, map_file);

  const auto mission = run_mission(63, run / "out", {"--world", world_file.string(), "--map", map_file.string()});
  const auto tree = test::read_file((run / "out" / "driver.log").string());
  EXPECT_NE(tree.find("of the map is known"), std::string::npos) << tree;
  EXPECT_EQ(tree.find("map made"), std::string::npos) << "the tree mapped the kitchen again:\n" << tree;
  const auto put_off = tree.find("put off until the others are carried: jam_purple");
  EXPECT_NE(put_off, std::string::npos) << tree;
  const auto red = tree.find("released jam_red");
  EXPECT_NE(red, std::string::npos) << tree;
  EXPECT_GT(red, put_off) << "the red jar comes after the purple one";
  const auto gave_up = tree.find("gave up on jam_purple");
  EXPECT_NE(gave_up, std::string::npos) << tree;
  EXPECT_GT(gave_up, red) << "looked for once more after the others, then given up";
  EXPECT_NE(tree.find("released honey"), std::string::npos) << tree;
  auto last_line = tree.substr(0, tree.find_last_not_of('\n') + 1);
  last_line = last_line.substr(last_line.rfind('\n') + 1);
  EXPECT_NE(last_line.find("tiago_bt: carried 2 of 3 targets (gave up: jam_purple)"), std::string::npos) << tree;
  // The tree gave a jar up: compose says the tree failed, and exits 1.
  EXPECT_EQ(mission.exit_code, std::optional<int>(1)) << mission.log;
  const auto compose = nlohmann::json::parse(test::read_file((run / "out" / "compose.json").string()), nullptr, false);
  EXPECT_EQ(compose.is_object() ? compose.value("reason", "") : "no compose.json", "tree_failed") << compose.dump(2);
  // Both jars that are there stand on the table.
  ASSERT_FALSE(mission.result.is_null()) << "no result.json\n" << mission.log;
  EXPECT_EQ(mission.result["jars_placed"].get<int>(), 2) << mission.result.dump(2);
  EXPECT_TRUE(mission.result["moved_objects"].empty()) << mission.result.dump(2);
  expect_contacts_reported(mission.result, run / "out");
  std::cout << "FIGURE mission_saved_map_two_jars_sim_time_s " << mission.result["sim_time_s"] << " s\n";
  if (!HasFailure()) fs::remove_all(run);
}

// A run given too little time ends at its limit, and both compose and the
// judge say that this is why it failed.
TEST(Mission, ARunThatReachesItsTimeLimitFailsWithThatReason) {
  const auto run = fs::temp_directory_path() / ("mission_time_limit_" + std::to_string(::getpid()));
  fs::remove_all(run);
  const auto mission = run_mission(64, run, {"--time-limit", "8"});
  EXPECT_EQ(mission.exit_code, std::optional<int>(1)) << mission.log;
  ASSERT_FALSE(mission.result.is_null()) << "no result.json\n" << mission.log;
  EXPECT_DOUBLE_EQ(mission.result["sim_time_s"].get<double>(), 8.0) << "the judge saw the very end";
  EXPECT_EQ(failure_reasons(mission.result).count("time_limit"), 1u) << mission.result.dump(2);
  const auto compose = nlohmann::json::parse(test::read_file((run / "compose.json").string()), nullptr, false);
  EXPECT_EQ(compose.is_object() ? compose.value("reason", "") : "no compose.json", "time_limit") << compose.dump(2);
  if (!HasFailure()) fs::remove_all(run);
}

// The services started one by one by hand, the tree first and the simulator
// last, give the very run that compose.sh gives: lockstep time starts once
// every participant is there, and from then on the run repeats bit for bit.
// (The choosing nodes and the arm scene read each topic as it was
// dds::kSettled before their tick, not the newest message DDS delivered.)
TEST(Mission, ServicesStartedByHandInAnyOrderGiveTheSameRunAsCompose) {
  const auto run = fs::temp_directory_path() / ("mission_by_hand_" + std::to_string(::getpid()));
  fs::remove_all(run);
  fs::create_directories(run / "hand");
  const auto map = run / "saved_map.yaml";
  save_perfect_map(kKitchen, map);
  const std::string tree = TIAGO_SOURCE_DIR "/services/bt/trees/one_jar.xml";
  auto env = test::dds_env(test::test_domain(65), "info");
  const std::string bin = TIAGO_BUILD_DIR;
  const auto hand = run / "hand";
  auto log = [&](const std::string& name) { return (hand / (name + ".log")).string(); };
  std::vector<std::unique_ptr<test::ChildProcess>> services;
  test::ChildProcess judge({bin + "/tests/eval/tiago_evaluate", "--out", (hand / "result.json").string()}, env,
                           log("evaluate"));
  test::ChildProcess bt({bin + "/services/bt/tiago_bt", tree}, env, log("driver"));
  for (const auto& argv : std::vector<std::vector<std::string>>{
           {bin + "/services/manipulation/tiago_manipulation"},
           {bin + "/services/perception/tiago_perception"},
           {bin + "/services/navigation/tiago_navigation"},
           {bin + "/services/planning/tiago_planning"},
           {bin + "/services/mapping/tiago_mapping", "--load", map.string()},
           {bin + "/simulator/tiago_sim", "--wait-for", "6", "--stop-on-leave"}}) {
    const auto name = fs::path(argv[0]).filename().string();
    services.push_back(std::make_unique<test::ChildProcess>(argv, env, log(name)));
  }
  EXPECT_EQ(bt.wait(300s), std::optional<int>(0)) << test::read_file(log("driver"));
  // The simulator stops when the tree leaves; then the rest, and the judge.
  EXPECT_EQ(services.back()->wait(30s), std::optional<int>(0)) << test::read_file(log("tiago_sim"));
  for (auto& s : services) s->signal(SIGINT);
  for (auto& s : services) EXPECT_EQ(s->wait(10s), std::optional<int>(0));
  judge.signal(SIGINT);
  judge.wait(10s);
  std::ifstream f(hand / "result.json");
  ASSERT_TRUE(f) << "no result.json\n" << test::read_file(log("evaluate"));
  const auto by_hand = nlohmann::json::parse(f);

  const auto composed = run_mission(66, run / "compose", {"--map", map.string()}, tree);
  // (compose.sh exits 1: one_jar.xml leaves two jars on the counter.)
  ASSERT_FALSE(composed.result.is_null()) << composed.log;
  std::cout << "FIGURE one_jar_saved_map_sim_time_s " << by_hand["sim_time_s"] << " s\n";
  EXPECT_EQ(by_hand["sim_time_s"], composed.result["sim_time_s"]);
  EXPECT_EQ(by_hand["distance_driven_m"], composed.result["distance_driven_m"]) << "bit for bit";
  EXPECT_EQ(by_hand["jars"], composed.result["jars"]) << by_hand.dump(2) << composed.result.dump(2);
  EXPECT_EQ(by_hand["jars_placed"].get<int>(), 1) << by_hand.dump(2);
  if (!HasFailure()) fs::remove_all(run);
}

}  // namespace
}  // namespace tiago
