// bench_mission: the whole stock mission through deploy/compose.sh, run
// after run, with what it costs: wall and simulated time, the simulator's
// lockstep overhead per tick, the simulated time over the judge's lower
// bound, the start (launch to simulated time 0) and the stop (last tick to
// exit), and the peak resident memory of all its processes together,
// sampled every 50 ms. A table per run on stderr, then the medians as
// FIGURE lines on stdout (DESIGN.md). Measure on a quiet machine: one run
// at a time, pinned with taskset if you compare.
#include "common/main.hpp"
#include "tests/bench/stats.hpp"
#include "tests/support/process.hpp"

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::system_clock;  // the services' log lines are stamped by it

struct Run {
  bool ok{false};
  double wall_s{0}, sim_s{0}, lower_bound_s{0}, overhead_ms_per_tick{0}, start_s{0}, stop_s{0}, peak_rss_mib{0};
};

/// Resident memory of `pid` (MiB), 0 if it is gone.
double rss_mib(pid_t pid) {
  std::ifstream f(fmt::format("/proc/{}/status", pid));
  for (std::string line; std::getline(f, line);)
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  return 0;
}

/// The wall-clock time of a log line "[HH:MM:SS.mmm] ..." on the day of `day`.
std::optional<Clock::time_point> stamp_of(const std::string& line, Clock::time_point day) {
  static const std::regex stamp(R"(^\[(\d\d):(\d\d):(\d\d)\.(\d\d\d)\])");
  std::smatch m;
  if (!std::regex_search(line, m, stamp)) return std::nullopt;
  const std::time_t t = Clock::to_time_t(day);
  std::tm tm{};
  localtime_r(&t, &tm);
  tm.tm_hour = std::stoi(m[1]);
  tm.tm_min = std::stoi(m[2]);
  tm.tm_sec = std::stoi(m[3]);
  return Clock::from_time_t(std::mktime(&tm)) + std::chrono::milliseconds(std::stoi(m[4]));
}

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

Run run_once(const std::string& tree, const std::filesystem::path& out, int domain) {
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out.parent_path());
  auto env = tiago::test::dds_env(domain, "info");
  env["TIAGO_BUILD_DIR"] = TIAGO_BUILD_DIR;
  const auto launched = Clock::now();
  tiago::test::ChildProcess compose({"/bin/bash", TIAGO_SOURCE_DIR "/deploy/compose.sh", "mission", tree, "--out",
                                     out.string()},
                                    env, (out.string() + ".log"));
  Run r;
  std::optional<int> code;
  while (!(code = compose.wait(50ms))) {
    double rss = rss_mib(compose.pid());
    for (const pid_t p : tiago::test::descendants(compose.pid())) rss += rss_mib(p);
    r.peak_rss_mib = std::max(r.peak_rss_mib, rss);
  }
  const auto exited = Clock::now();
  std::ifstream result_file(out / "result.json");
  if (*code != 0 || !result_file) {
    fmt::print(stderr, "bench_mission: the mission ended with {} (log {}.log)\n", *code, out.string());
    return r;
  }
  const auto result = nlohmann::json::parse(result_file);
  r.sim_s = result.at("sim_time_s").get<double>();
  r.lower_bound_s = result.at("lower_bound_s").at("total").get<double>();
  r.wall_s = seconds(exited - launched);
  // The simulator's log: when the last participant joined (simulated time
  // 0 starts then), and its summary line when it stopped.
  std::ifstream sim_log(out / "sim.log");
  static const std::regex summary(R"(stopped at t = [0-9.]+ s after (\d+) steps )"
                                   R"(.*publishing ([0-9.]+) s, commands [0-9.]+ s, waiting ([0-9.]+) s)");
  std::optional<Clock::time_point> started, stopped;
  for (std::string line; std::getline(sim_log, line);) {
    std::smatch m;
    if (line.find("joined lockstep") != std::string::npos) started = stamp_of(line, launched);
    if (std::regex_search(line, m, summary)) {
      stopped = stamp_of(line, launched);
      r.overhead_ms_per_tick = 1e3 * (std::stod(m[2]) + std::stod(m[3])) / std::stod(m[1]);
    }
  }
  if (!started || !stopped) {
    fmt::print(stderr, "bench_mission: {} lacks the start or the summary line\n", (out / "sim.log").string());
    return r;
  }
  r.start_s = seconds(*started - launched);
  r.stop_s = seconds(exited - *stopped);
  r.ok = result.at("success").get<bool>();
  return r;
}

/// The runs one after the other, a table row each, then the figures.
int bench(int runs, const std::string& tree, const std::string& out, int domain) {
  std::vector<Run> done;
  fmt::print(stderr, "{:>4} {:>8} {:>8} {:>6} {:>12} {:>8} {:>7} {:>7} {:>9}\n", "run", "wall s", "sim s", "rtf",
             "overhead ms", "sim/lb", "start s", "stop s", "peak MiB");
  for (int i = 1; i <= runs; ++i) {
    const Run r = run_once(tree, std::filesystem::path(out) / fmt::format("run-{}", i), domain);
    if (!r.ok) {
      fmt::print(stderr, "bench_mission: run {} failed: no figures\n", i);
      return 1;
    }
    fmt::print(stderr, "{:>4} {:>8.2f} {:>8.2f} {:>6.2f} {:>12.3f} {:>8.2f} {:>7.2f} {:>7.2f} {:>9.1f}\n", i, r.wall_s,
               r.sim_s, r.sim_s / r.wall_s, r.overhead_ms_per_tick, r.sim_s / r.lower_bound_s, r.start_s, r.stop_s,
               r.peak_rss_mib);
    done.push_back(r);
  }
  const auto median = [&](auto field) {
    std::vector<double> v;
    for (const auto& r : done) v.push_back(field(r));
    return tiago::stats::percentile(v, 0.5);
  };
  fmt::print("FIGURE mission_wall_s {:.2f} s\n", median([](const Run& r) { return r.wall_s; }));
  fmt::print("FIGURE mission_sim_s {:.2f} s\n", median([](const Run& r) { return r.sim_s; }));
  fmt::print("FIGURE mission_rtf {:.2f} ratio\n", median([](const Run& r) { return r.sim_s / r.wall_s; }));
  fmt::print("FIGURE lockstep_overhead_ms_per_tick {:.3f} ms\n",
             median([](const Run& r) { return r.overhead_ms_per_tick; }));
  fmt::print("FIGURE sim_over_lower_bound {:.2f} ratio\n",
             median([](const Run& r) { return r.sim_s / r.lower_bound_s; }));
  fmt::print("FIGURE mission_start_s {:.2f} s\n", median([](const Run& r) { return r.start_s; }));
  fmt::print("FIGURE mission_stop_s {:.2f} s\n", median([](const Run& r) { return r.stop_s; }));
  fmt::print("FIGURE peak_rss_mib {:.1f} MiB\n", median([](const Run& r) { return r.peak_rss_mib; }));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_mission: runs the stock mission (deploy/compose.sh mission) --runs times, one after the other, "
               "and prints what it costs as FIGURE lines: medians of the runs"};
  int runs = 3;
  std::string tree = TIAGO_SOURCE_DIR "/services/bt/trees/three_jars.xml";
  std::string out = (std::filesystem::temp_directory_path() / "bench_mission").string();
  int domain = 90;
  app.add_option("--runs", runs, "missions to run")->check(CLI::Range(1, 50))->capture_default_str();
  app.add_option("--tree", tree, "the behaviour tree")->check(CLI::ExistingFile)->capture_default_str();
  app.add_option("--out", out, "where each run's folder goes (run-1, run-2, ...)")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain of the runs")->check(CLI::Range(0, 232))->capture_default_str();
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("bench_mission", [&] { return bench(runs, tree, out, domain); });
}
