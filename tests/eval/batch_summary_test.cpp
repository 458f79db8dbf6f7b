// The batch summary: the Wilson interval, the percentile, the outcome of a
// run from its files (a crash without result.json included) and the
// failure histogram.
#include "tests/eval/batch_summary.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

namespace tiago::eval {
namespace {

using nlohmann::json;

// Reference values: the closed form of Wilson (1927) with z = 1.96;
// 0 of n has the upper end z^2 / (n + z^2).
TEST(WilsonInterval, KnownValues) {
  const auto none = wilson_interval(0, 10);
  EXPECT_DOUBLE_EQ(none.low, 0.0);
  EXPECT_NEAR(none.high, 1.96 * 1.96 / (10 + 1.96 * 1.96), 1e-12);
  EXPECT_NEAR(none.high, 0.27754, 1e-5);
  const auto all = wilson_interval(10, 10);
  EXPECT_NEAR(all.low, 0.72246, 1e-5);
  EXPECT_DOUBLE_EQ(all.high, 1.0);
  const auto most = wilson_interval(45, 50);
  EXPECT_NEAR(most.low, 0.78640, 1e-5);
  EXPECT_NEAR(most.high, 0.95652, 1e-5);
  const auto half = wilson_interval(1, 2);
  EXPECT_NEAR(half.low, 0.09453, 1e-5);
  EXPECT_NEAR(half.high, 0.90547, 1e-5);
}

TEST(WilsonInterval, NoRunsIsTheWholeRangeAndNonsenseThrows) {
  const auto nothing = wilson_interval(0, 0);
  EXPECT_EQ(nothing.low, 0.0);
  EXPECT_EQ(nothing.high, 1.0);
  EXPECT_THROW(wilson_interval(3, 2), std::invalid_argument);
  EXPECT_THROW(wilson_interval(-1, 2), std::invalid_argument);
}

TEST(Percentile, InterpolatesBetweenTheClosestRanks) {
  EXPECT_EQ(percentile({}, 50), std::nullopt);
  EXPECT_DOUBLE_EQ(*percentile({7}, 90), 7.0);
  EXPECT_DOUBLE_EQ(*percentile({4, 1, 3, 2}, 50), 2.5) << "unsorted input";
  EXPECT_DOUBLE_EQ(*percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 90), 9.1);
  EXPECT_DOUBLE_EQ(*percentile({1, 2, 3}, 0), 1.0);
  EXPECT_DOUBLE_EQ(*percentile({1, 2, 3}, 100), 3.0);
  EXPECT_THROW(percentile({1}, 101), std::invalid_argument);
}

TEST(ParseSeeds, RangesAndLists) {
  EXPECT_EQ(parse_seeds("1-3"), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(parse_seeds("7"), (std::vector<int>{7}));
  EXPECT_EQ(parse_seeds("9,1-2,5"), (std::vector<int>{1, 2, 5, 9}));
  for (const char* bad : {"", "3-1", "a-b", "1,,2", "1-2,2", "-3", "1-"})
    EXPECT_THROW(parse_seeds(bad), std::invalid_argument) << bad;
}

/// A judge's result.json in the shape tiago_evaluate writes.
json result(bool success, int placed, double sim_time, json failures = json::array(), int collisions = 0) {
  return {{"success", success},
          {"jars_placed", placed},
          {"jars_total", 3},
          {"sim_time_s", sim_time},
          {"wall_time_s", sim_time / 4},
          {"distance_driven_m", 20.0},
          {"collisions", collisions},
          {"contacts", json::array()},
          {"moved_objects", json::array()},
          {"lower_bound_s", {{"drive", 20.0}, {"joints", 20.0}, {"total", 40.0}}},
          {"jars", json::array()},
          {"failures", failures}};
}

json compose(int exit, const std::string& reason, double wall = 60, const std::string& service = "") {
  json j{{"exit", exit}, {"reason", reason}, {"wall_time_s", wall}, {"time_limit_s", 320.0}};
  if (!service.empty()) {
    j["service"] = service;
    j["detail"] = service + " exited with code 134";
  }
  return j;
}

json failure(const std::string& reason, const std::string& detail) { return {{"reason", reason}, {"detail", detail}}; }

TEST(RunOutcome, ASuccessNeedsTheJudgeAndComposeToAgree) {
  const auto ok = make_outcome(1, "r/seed-1", result(true, 3, 100), compose(0, "ok"));
  EXPECT_TRUE(ok.success);
  EXPECT_TRUE(ok.reasons.empty());
  EXPECT_EQ(ok.jars_placed, 3);
  EXPECT_EQ(*ok.sim_time_s, 100);
  EXPECT_EQ(*ok.wall_time_s, 60) << "compose's wall time, start-up included";
  EXPECT_EQ(*ok.lower_bound_s, 40);
  EXPECT_EQ(*ok.time_limit_s, 320);
  // The jars are placed, but the tree said it failed.
  const auto tree = make_outcome(2, "r/seed-2", result(true, 3, 100), compose(1, "tree_failed"));
  EXPECT_FALSE(tree.success);
  EXPECT_EQ(tree.reasons, std::vector<std::string>{"tree_failed"});
}

TEST(RunOutcome, EachReasonOnceTheJudgesFirst) {
  const auto r = make_outcome(3, "r/seed-3",
                              result(false, 1, 300,
                                     {failure("contact", "arm_5_link touched counter_east at 40.1 s"),
                                      failure("contact", "gripper touched counter_east at 41.0 s"),
                                      failure("jar_not_placed", "jam_red is on the counter"),
                                      failure("time_limit", "320 s reached")},
                                     2),
                              compose(1, "time_limit"));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reasons, (std::vector<std::string>{"contact", "jar_not_placed", "time_limit"}));
  EXPECT_EQ(r.details.size(), 4u);
  EXPECT_EQ(r.contacts, 2);
  // A tree that gave up is not a reason of its own when the judge has one.
  const auto gave_up = make_outcome(4, "r/seed-4", result(false, 2, 90, {failure("jar_not_placed", "honey")}),
                                    compose(1, "tree_failed"));
  EXPECT_EQ(gave_up.reasons, std::vector<std::string>{"jar_not_placed"});
  // A crash is named even when the judge wrote its result.
  const auto crashed = make_outcome(5, "r/seed-5", result(false, 0, 30, {failure("jar_not_placed", "all three")}),
                                    compose(1, "crash", 20, "navigation"));
  EXPECT_EQ(crashed.reasons, (std::vector<std::string>{"jar_not_placed", "crash"}));
}

TEST(RunOutcome, WithoutAResultTheReasonIsComposes) {
  const auto crash = make_outcome(6, "r/seed-6", std::nullopt, compose(1, "crash", 20, "sim"));
  EXPECT_FALSE(crash.success);
  EXPECT_EQ(crash.reasons, std::vector<std::string>{"crash"});
  EXPECT_EQ(crash.details, std::vector<std::string>{"crash: sim exited with code 134"});
  EXPECT_FALSE(crash.sim_time_s);
  EXPECT_EQ(make_outcome(7, "", std::nullopt, compose(1, "wall_timeout")).reasons,
            std::vector<std::string>{"wall_timeout"});
  EXPECT_EQ(make_outcome(8, "", std::nullopt, compose(0, "ok")).reasons, std::vector<std::string>{"no_result"});
  EXPECT_EQ(make_outcome(9, "", std::nullopt, std::nullopt).reasons, std::vector<std::string>{"crash"});
  // Today's judge, without a failures list.
  json old = result(false, 2, 100);
  old.erase("failures");
  EXPECT_EQ(make_outcome(10, "", old, compose(1, "tree_failed")).reasons,
            std::vector<std::string>{"jar_not_placed"});
}

TEST(RunOutcome, ReadFromARunFolderWithoutResultJsonIsACrash) {
  const auto dir = std::filesystem::temp_directory_path() / ("batch_summary_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "seed-1");
  std::ofstream(dir / "seed-1" / "compose.json") << compose(1, "crash", 12, "perception").dump();
  std::ofstream(dir / "seed-1" / "result.json") << "{ not json";  // cut short as the judge died
  const auto r = read_run(1, dir / "seed-1");
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.reasons, std::vector<std::string>{"crash"});
  EXPECT_EQ(r.run_dir, (dir / "seed-1").string());
  EXPECT_EQ(read_run(2, dir / "seed-2").reasons, std::vector<std::string>{"crash"}) << "no folder at all";
  std::filesystem::remove_all(dir);
}

TEST(BatchSummary, TheHistogramCountsACrashedRunAndEachReasonOncePerRun) {
  std::vector<RunOutcome> runs{
      make_outcome(3, "r/seed-3", result(true, 3, 120), compose(0, "ok", 50)),
      make_outcome(1, "r/seed-1", result(true, 3, 100), compose(0, "ok", 40)),
      make_outcome(2, "r/seed-2", std::nullopt, compose(1, "crash", 10, "sim")),
      make_outcome(4, "r/seed-4",
                   result(false, 2, 200,
                          {failure("contact", "a"), failure("contact", "b"), failure("jar_not_placed", "c")}, 5),
                   compose(1, "tree_failed", 80)),
  };
  const auto s = summarise(runs, {1, "three_jars.xml", "1-4", 2, 3600.0});
  EXPECT_EQ(s.runs, 4);
  EXPECT_EQ(s.successes, 2);
  EXPECT_DOUBLE_EQ(s.success_rate, 0.5);
  EXPECT_NEAR(s.success_rate_ci95.low, wilson_interval(2, 4).low, 1e-12);
  EXPECT_EQ(s.jars_placed_total, 8);
  EXPECT_EQ(s.jars_total, 9) << "the crashed run's jars are unknown";
  EXPECT_EQ(s.judged, 3);
  EXPECT_EQ(s.contacts_total, 5);
  EXPECT_EQ(s.failures, (std::vector<std::pair<std::string, int>>{{"contact", 1}, {"crash", 1}, {"jar_not_placed", 1}}));
  EXPECT_EQ(s.sim_time_s.count, 3) << "the crash has no simulated time";
  EXPECT_DOUBLE_EQ(*s.sim_time_s.median, 120);
  EXPECT_DOUBLE_EQ(*s.wall_time_s.median, 45) << "every run has compose's wall time";
  EXPECT_DOUBLE_EQ(*s.sim_over_lower_bound.median, 3.0);
  EXPECT_DOUBLE_EQ(*s.runs_per_hour, 4.0);
  ASSERT_EQ(s.per_run.size(), 4u);
  EXPECT_EQ(s.per_run[0].seed, 1) << "by seed";

  const auto j = to_json(s);
  for (const char* key : {"level", "tree", "runs", "successes", "success_rate", "success_rate_ci95",
                          "jars_placed_total", "contacts_total", "sim_time_s", "wall_time_s", "sim_over_lower_bound",
                          "failures", "runs_per_hour", "per_run"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["failures"]["crash"], 1);
  EXPECT_EQ(j["per_run"][1]["seed"], 2);
  EXPECT_EQ(j["per_run"][1]["success"], false);
  EXPECT_TRUE(j["per_run"][1]["sim_time_s"].is_null());
  EXPECT_EQ(j["per_run"][1]["run_dir"], "r/seed-2");
  int successes = 0;
  for (const auto& r : j["per_run"]) successes += r["success"].get<bool>();
  EXPECT_EQ(successes, j["successes"].get<int>());

  const auto md = to_markdown(s);
  EXPECT_NE(md.find("| 2 | FAIL | crash | crash | - | - | - |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 4 | FAIL | contact, jar_not_placed | tree_failed | 2 of 3 | 5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("counts once for each"), std::string::npos) << md;
  EXPECT_NE(md.find("| crash | 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("r/seed-4"), std::string::npos) << md;
  EXPECT_NE(headline(s).find("2 of 4 runs succeeded (50 %"), std::string::npos) << headline(s);
  EXPECT_EQ(progress_line(s.per_run[1]), "seed 2: FAIL (crash), run ended: crash, sim - s, wall 10.0 s");
  EXPECT_EQ(progress_line(s.per_run[3]),
            "seed 4: FAIL (contact, jar_not_placed), 2 of 3 jars, run ended: tree_failed, sim 200.0 s, wall 80.0 s");
  EXPECT_EQ(progress_line(s.per_run[0]), "seed 1: ok, 3 of 3 jars, sim 100.0 s, wall 40.0 s");
}

TEST(BatchSummary, AnEmptyBatchHasNoFigures) {
  const auto s = summarise({}, {1, "", "", 1, std::nullopt});
  EXPECT_EQ(s.runs, 0);
  EXPECT_EQ(s.success_rate, 0.0);
  EXPECT_FALSE(s.sim_time_s.median);
  EXPECT_TRUE(to_json(s)["sim_time_s"]["median"].is_null());
  EXPECT_FALSE(to_markdown(s).empty());
}

}  // namespace
}  // namespace tiago::eval

namespace tiago::eval {
namespace {

TEST(BatchSummary, TheTreesLastComplaintIsTheCauseAndRunsWithTheSameCauseCountTogether) {
  const std::string log =
      "[07:24:00.443] [tiago_bt] [info] bt: t = 20.1 s: map made\n"
      "[07:24:00.443] [tiago_bt] [warning] bt: t = 26.9 s: to the jar failed: planning failed: goal occupied: no free "
      "cell within 0.3 m of the goal\n"
      "[07:24:16.794] [tiago_bt] [warning] bt: t = 51.9 s: Place failed: the retreat at (0.555, -0.119, 0.729) in "
      "base_link: no IK\n"
      "[07:24:36.394] [tiago_bt] [warning] tiago_bt: the tree succeeded without carrying every target\n"
      "[07:24:36.481] [tiago_bt] [info] tiago_bt: carried 1 of 3 targets (gave up: honey, jam_purple)\n";
  EXPECT_EQ(last_tree_failure(log), "Place failed: the retreat at (#, #, #) in base_link: no IK");
  EXPECT_EQ(last_tree_failure("[x] [tiago_bt] [info] tiago_bt: carried 3 of 3 targets\n"), "");
  RunOutcome a, b, c;
  a.seed = 1;
  b.seed = 2;
  c.seed = 3;
  a.reasons = b.reasons = {"jar_not_placed"};
  a.tree_failure = b.tree_failure = "Navigate failed: did not arrive in time";
  c.success = true;
  c.tree_failure = "no jam_red in sight";  // a success's complaints are not failures
  const auto s = summarise({a, b, c}, {});
  ASSERT_EQ(s.tree_failures.size(), 1u);
  EXPECT_EQ(s.tree_failures[0], (std::pair<std::string, int>{"Navigate failed: did not arrive in time", 2}));
  EXPECT_EQ(to_json(s)["tree_failures"]["Navigate failed: did not arrive in time"], 2);
}

}  // namespace
}  // namespace tiago::eval
