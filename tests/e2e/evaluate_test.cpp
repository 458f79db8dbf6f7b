// The batch evaluation end to end, as a user runs it: deploy/evaluate.sh
// generates a kitchen variant per seed (tiago_variants), runs the mission
// on each through deploy/compose.sh, two at once on DDS domains of their
// own, and summarises them (tiago_batch_summary): summary.json agrees with
// its runs, every run folder holds its result and pictures, and the exit
// code follows --min-success.
#include "tests/support/process.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace tiago {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::string kEvaluate = TIAGO_SOURCE_DIR "/deploy/evaluate.sh";

std::map<std::string, std::string> evaluate_env(int domain_offset) {
  auto env = test::dds_env(test::test_domain(domain_offset), "info");
  env["TIAGO_BUILD_DIR"] = TIAGO_BUILD_DIR;
  env["TIAGO_EVAL_DOMAIN_BASE"] = std::to_string(test::test_domain(domain_offset));
  return env;
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream f(file);
  if (!f) return nullptr;
  return nlohmann::json::parse(f, nullptr, false);
}

TEST(Evaluate, TwoSeedsOfLevelOneInTwoJobsGiveASummaryThatAgreesWithItsRuns) {
  const auto out = fs::temp_directory_path() / ("evaluate_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const auto log = test::temp_log("evaluate_two_seeds");
  test::ChildProcess evaluate({"/bin/bash", kEvaluate, "--level", "1", "--seeds", "1-2", "--jobs", "2", "--out",
                               out.string(), "--min-success", "1"},
                              evaluate_env(86), log);
  const auto code = evaluate.wait(870s);
  const auto text = test::read_file(log);
  ASSERT_TRUE(code.has_value()) << "evaluate.sh did not end\n" << text;
  std::cout << text;

  const auto summary = read_json(out / "summary.json");
  ASSERT_TRUE(summary.is_object()) << "no summary.json\n" << text;
  for (const char* key : {"level", "tree", "runs", "successes", "success_rate", "success_rate_ci95",
                          "jars_placed_total", "contacts_total", "sim_time_s", "wall_time_s", "sim_over_lower_bound",
                          "failures", "runs_per_hour", "per_run"})
    EXPECT_TRUE(summary.contains(key)) << key << "\n" << summary.dump(2);
  EXPECT_EQ(summary["level"], 1);
  EXPECT_EQ(summary["runs"], 2);
  for (const char* key : {"median", "p90"}) {
    EXPECT_TRUE(summary["sim_time_s"].contains(key)) << key;
    EXPECT_TRUE(summary["wall_time_s"].contains(key)) << key;
  }
  EXPECT_TRUE(summary["sim_over_lower_bound"].contains("median"));
  EXPECT_GT(summary["runs_per_hour"].get<double>(), 0.0);

  // The figures are those of the runs.
  const auto& runs = summary["per_run"];
  ASSERT_EQ(runs.size(), 2u) << summary.dump(2);
  int successes = 0, jars = 0, contacts = 0;
  std::map<std::string, int> histogram;
  std::set<int> domains;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = runs[i];
    SCOPED_TRACE("seed " + r["seed"].dump());
    EXPECT_EQ(r["seed"], static_cast<int>(i) + 1);
    for (const char* key : {"seed", "success", "reasons", "jars_placed", "contacts", "sim_time_s", "wall_time_s",
                            "run_dir"})
      EXPECT_TRUE(r.contains(key)) << key;
    successes += r["success"].get<bool>();
    jars += r["jars_placed"].get<int>();
    contacts += r["contacts"].get<int>();
    EXPECT_EQ(r["success"].get<bool>(), r["reasons"].empty()) << r.dump(2);
    for (const auto& reason : r["reasons"]) ++histogram[reason.get<std::string>()];
    // The run folder: the judge's result, how compose ended, the pictures.
    const fs::path dir = r["run_dir"].get<std::string>();
    EXPECT_EQ(dir, out / "runs" / ("seed-" + r["seed"].dump()));
    const auto result = read_json(dir / "result.json");
    ASSERT_TRUE(result.is_object()) << "no result.json in " << dir << "\n"
                                    << test::read_file((dir / "compose.log").string());
    EXPECT_EQ(result["success"].get<bool>() && r["reasons"].empty(), r["success"].get<bool>());
    EXPECT_EQ(result["jars_placed"], r["jars_placed"]);
    EXPECT_EQ(result["sim_time_s"], r["sim_time_s"]);
    for (const char* picture : {"top_down_start.png", "top_down_end.png", "head_camera_start.png",
                                "head_camera_end.png"})
      EXPECT_TRUE(fs::exists(dir / picture)) << picture << " in " << dir;
    const auto compose = read_json(dir / "compose.json");
    ASSERT_TRUE(compose.is_object()) << "no compose.json in " << dir;
    EXPECT_TRUE(compose.contains("reason")) << compose.dump(2);
    EXPECT_GE(compose["time_limit_s"].get<double>(), 120.0) << "max(120, 8 x the lower bound)";
    domains.insert(compose["domain"].get<int>());
    EXPECT_TRUE(fs::exists(out / "worlds" / ("seed-" + r["seed"].dump() + ".yaml")));
  }
  EXPECT_EQ(domains.size(), 2u) << "the two jobs ran at once, each on its own DDS domain";
  EXPECT_EQ(summary["successes"].get<int>(), successes);
  EXPECT_DOUBLE_EQ(summary["success_rate"].get<double>(), successes / 2.0);
  const double low = summary["success_rate_ci95"][0], high = summary["success_rate_ci95"][1];
  EXPECT_LE(low, successes / 2.0);
  EXPECT_GE(high, successes / 2.0);
  EXPECT_EQ(summary["jars_placed_total"].get<int>(), jars);
  EXPECT_EQ(summary["contacts_total"].get<int>(), contacts);
  using Histogram = std::map<std::string, int>;
  EXPECT_EQ(summary["failures"].get<Histogram>(), histogram) << summary.dump(2);

  // One progress line per run, the summary for a person, and the exit code
  // of --min-success 1: 0 only if both succeeded.
  EXPECT_NE(text.find("[1/2]"), std::string::npos) << text;
  EXPECT_NE(text.find("[2/2]"), std::string::npos) << text;
  const auto md = test::read_file((out / "summary.md").string());
  EXPECT_NE(md.find("| seed |"), std::string::npos) << md;
  EXPECT_EQ(*code, successes == 2 ? 0 : 1) << text;
  std::cout << "FIGURE evaluate_l1_two_seeds_successes " << successes << " runs\n";
  if (!HasFailure()) fs::remove_all(out);
}

TEST(Evaluate, BadArgumentsExitWithTwoAndSayWhy) {
  const auto log = test::temp_log("evaluate_bad");
  for (const auto& [args, says] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--seeds", "1-2"}, "--level is needed"},
           {{"--level", "1", "--seeds", "5-2"}, "5 comes after 2"},
           {{"--level", "1", "--seeds", "1-2", "--jobs", "two"}, "--jobs"},
           {{"--level", "1", "--seeds", "1-2", "--min-success", "1.5"}, "--min-success"},
           {{"--level", "1", "--seeds", "1-2", "--tree", "/no/such/tree.xml"}, "no tree file"},
           {{"--level", "1", "--seeds", "1-2", "--frobnicate"}, "unknown argument"}}) {
    std::vector<std::string> argv{"/bin/bash", kEvaluate};
    argv.insert(argv.end(), args.begin(), args.end());
    test::ChildProcess evaluate(argv, evaluate_env(87), log);
    EXPECT_EQ(evaluate.wait(30s), std::optional<int>(2)) << says;
    EXPECT_NE(test::read_file(log).find(says), std::string::npos) << test::read_file(log);
  }
}

}  // namespace
}  // namespace tiago
