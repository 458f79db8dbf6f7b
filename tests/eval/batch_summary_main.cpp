// tiago_batch_summary: the figures of a batch evaluation (deploy/evaluate.sh)
// from its runs' result.json and compose.json, as summary.json and summary.md.
#include "common/logging.hpp"
#include "common/main.hpp"
#include "tests/eval/batch_summary.hpp"

#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_batch_summary: reads DIR/runs/seed-N/{result.json,compose.json} for every seed and writes\n"
      "DIR/summary.json and DIR/summary.md: the success rate with its 95 % Wilson interval, the failure\n"
      "histogram (a run counts once for each of its reasons), the median and p90 times, one row per seed.\n"
      "A seed without a result (a crash) is a failure, never left out. Prints the headline.\n"
      "Exit code 0 if the success rate is at least --min-success, 1 if not, 2 on bad arguments."};
  std::string dir, seeds_spec, tree;
  int level = 0, jobs = 1, progress = -1;
  double wall_time = -1, min_success = 0;
  app.add_option("--dir", dir, "the batch's folder (its runs in DIR/runs/seed-N)")->required();
  app.add_option("--seeds", seeds_spec, "the seeds run: A-B, or a list like 1,4,7-9 (needed but with --progress)");
  app.add_option("--level", level, "the variants' level (needed but with --progress)")->check(CLI::Range(1, 3));
  app.add_option("--tree", tree, "the tree the runs used (for the report)");
  app.add_option("--jobs", jobs, "the runs made in parallel (for the report)")->check(CLI::PositiveNumber);
  app.add_option("--wall-time", wall_time, "s of wall time the whole batch took (for runs per hour)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--min-success", min_success, "the least success rate for exit code 0")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--progress", progress, "print the progress line of this seed's run only, write nothing")
      ->check(CLI::NonNegativeNumber);
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_batch_summary", [&] {
    namespace eval = tiago::eval;
    const std::filesystem::path root(dir);
    auto run_dir = [&root](int seed) { return root / "runs" / ("seed-" + std::to_string(seed)); };
    if (progress >= 0) {
      std::cout << eval::progress_line(eval::read_run(progress, run_dir(progress))) << std::endl;
      return 0;
    }
    if (seeds_spec.empty() || level == 0) {
      tiago::log::error("tiago_batch_summary: --seeds and --level are needed (see --help)");
      return tiago::kExitUsage;
    }
    std::vector<int> seeds;
    try {
      seeds = eval::parse_seeds(seeds_spec);
    } catch (const std::invalid_argument& e) {
      tiago::log::error("tiago_batch_summary: {}", e.what());
      return tiago::kExitUsage;
    }
    std::vector<eval::RunOutcome> runs;
    for (int seed : seeds) runs.push_back(eval::read_run(seed, run_dir(seed)));
    eval::BatchInfo info{level, tree, seeds_spec, jobs, std::nullopt};
    if (wall_time >= 0) info.wall_time_s = wall_time;
    const auto summary = eval::summarise(std::move(runs), info);
    for (const auto& [name, body] : {std::pair{std::string("summary.json"), eval::to_json(summary).dump(2) + "\n"},
                                     std::pair{std::string("summary.md"), eval::to_markdown(summary)}}) {
      std::ofstream f(root / name);
      f << body;
      if (!f) throw std::runtime_error("could not write " + (root / name).string());
    }
    std::cout << eval::headline(summary) << "\n"
              << "summary: " << (root / "summary.md").string() << ", " << (root / "summary.json").string()
              << std::endl;
    return summary.success_rate >= min_success - 1e-12 ? 0 : 1;  // 7 of 10 meets 0.7
  });
}
