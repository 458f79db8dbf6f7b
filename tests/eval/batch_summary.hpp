#pragma once
/// @file
/// The summary of a batch evaluation (deploy/evaluate.sh): one outcome per
/// seed from the run's result.json (the judge, tiago_evaluate) and
/// compose.json (how deploy/compose.sh ended), and the batch's figures:
/// the success rate with its Wilson interval, the failure histogram, the
/// medians and 90th percentiles of the times. No I/O but read_run().

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tiago::eval {

/// A two-sided interval of a proportion, in [0, 1].
struct Interval {
  double low{0};
  double high{1};
};

/// The Wilson score interval of `successes` in `runs` trials (E. B. Wilson,
/// "Probable inference, the law of succession, and statistical inference",
/// JASA 22, 1927): unlike the normal approximation it stays inside [0, 1]
/// and is not empty at 0 or n successes, which small batches need. z = 1.96
/// gives the 95 % interval. [0, 1] when `runs` is 0.
/// @throws std::invalid_argument unless 0 <= successes <= runs.
Interval wilson_interval(int successes, int runs, double z = 1.96);

/// The `p`-th percentile (0..100) of `values`, interpolated linearly
/// between the closest ranks (rank p/100 * (n - 1), numpy's default);
/// nothing if `values` is empty.
/// @throws std::invalid_argument if p is outside [0, 100].
std::optional<double> percentile(std::vector<double> values, double p);

/// The seeds of "A-B" or of a list of seeds and ranges ("1,4,7-9"), sorted.
/// @throws std::invalid_argument on anything else, or a seed given twice.
std::vector<int> parse_seeds(const std::string& spec);

/// What became of one seed's run.
struct RunOutcome {
  int seed{0};
  std::string run_dir;
  bool success{false};
  bool judged{false};  ///< the judge's result.json was there
  /// Why it failed, each reason once, in the judge's order, then compose's
  /// ("crash", "time_limit", ...); empty for a success.
  std::vector<std::string> reasons;
  /// The judge's failure details ("human text"), and compose's for a crash.
  std::vector<std::string> details;
  int jars_placed{0};
  int jars_total{0};
  int contacts{0};
  std::optional<double> sim_time_s;      ///< the judge's; none without result.json
  std::optional<double> wall_time_s;     ///< compose's whole run; else the judge's
  std::optional<double> lower_bound_s;   ///< the judge's lower_bound_s.total
  std::optional<double> time_limit_s;    ///< the limit compose ran with
  std::string compose_reason;            ///< compose.json's reason; "" if none
  /// The tree's last complaint (driver.log), numbers as '#': the cause
  /// behind the judge's outcome, such as "to the jar failed: planning
  /// failed: goal occupied: ..."; "" if it said none.
  std::string tree_failure;
};

/// The last failure tiago_bt's log `driver_log` reports (its last warning
/// before the tree ended, without the time stamps), with every number
/// replaced by '#' so that runs with the same cause count together, and
/// cut to 120 characters; "" if there is none.
std::string last_tree_failure(const std::string& driver_log);

/// The outcome of a run from its result.json and compose.json (either may
/// be missing: nullopt). The run succeeds only if the judge says so and
/// compose ended "ok". Reasons: each distinct `failures[].reason` of the
/// judge; compose's reason when it is "crash", "time_limit",
/// "wall_timeout" or "interrupted", or when it is "tree_failed" and the
/// judge found nothing wrong; "jar_not_placed" for a judge without a
/// failures list that placed fewer jars than there are; "no_result" if
/// compose ended but the judge wrote nothing; "crash" if neither file is
/// there (compose itself died).
RunOutcome make_outcome(int seed, std::string run_dir, const std::optional<nlohmann::json>& result,
                        const std::optional<nlohmann::json>& compose);

/// make_outcome() of `dir`/result.json and `dir`/compose.json; a file
/// that is missing or not valid JSON counts as missing.
RunOutcome read_run(int seed, const std::filesystem::path& dir);

/// What the batch was, besides its runs.
struct BatchInfo {
  int level{0};
  std::string tree;
  std::string seeds;               ///< as given: "1-50"
  int jobs{1};
  std::optional<double> wall_time_s;  ///< the whole batch, for runs per hour
};

/// A median and a 90th percentile; none of either if there were no values.
struct Spread {
  std::optional<double> median;
  std::optional<double> p90;
  int count{0};  ///< the runs that had a value
};

struct BatchSummary {
  BatchInfo info;
  int runs{0};
  int successes{0};
  double success_rate{0};
  Interval success_rate_ci95;
  int jars_placed_total{0};
  int jars_total{0};  ///< over the runs with a result (a crash's jars are unknown)
  int judged{0};      ///< the runs with a result
  int contacts_total{0};
  Spread sim_time_s;
  Spread wall_time_s;
  Spread sim_over_lower_bound;
  /// Reason -> the number of runs with it (a run counts once per reason).
  std::vector<std::pair<std::string, int>> failures;
  /// The tree's last complaint -> the number of failed runs that ended on it.
  std::vector<std::pair<std::string, int>> tree_failures;
  std::optional<double> runs_per_hour;
  std::vector<RunOutcome> per_run;  ///< by seed
};

/// The batch's figures over `runs`.
BatchSummary summarise(std::vector<RunOutcome> runs, BatchInfo info);

/// summary.json: the figures, `failures` {reason: runs}, `per_run`.
nlohmann::json to_json(const BatchSummary& summary);

/// summary.md: the headline, the failure histogram and one row per seed.
std::string to_markdown(const BatchSummary& summary);

/// One run as a progress line: "seed 3: FAIL (contact, time_limit), sim 320.0 s, wall 141.2 s".
std::string progress_line(const RunOutcome& run);

/// One line: "level 1: 7 of 10 runs succeeded (70 %, 95 % CI 40-89 %); ...".
std::string headline(const BatchSummary& summary);

}  // namespace tiago::eval
