#include "tests/eval/batch_summary.hpp"

#include "common/text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace tiago::eval {

namespace {

using nlohmann::json;

std::optional<double> number(const json& j, const char* key) {
  if (j.is_object() && j.contains(key) && j[key].is_number()) return j[key].get<double>();
  return std::nullopt;
}

int integer(const json& j, const char* key, int otherwise) {
  if (j.is_object() && j.contains(key) && j[key].is_number()) return static_cast<int>(std::lround(j[key].get<double>()));
  return otherwise;
}

std::string text(const json& j, const char* key) {
  if (j.is_object() && j.contains(key) && j[key].is_string()) return j[key].get<std::string>();
  return {};
}

std::optional<json> read_json(const std::filesystem::path& file) {
  std::ifstream f(file);
  if (!f) return std::nullopt;
  json j = json::parse(f, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

Spread spread(const std::vector<double>& values) {
  return {percentile(values, 50), percentile(values, 90), static_cast<int>(values.size())};
}

json to_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json to_json(const Spread& s) { return {{"median", to_json(s.median)}, {"p90", to_json(s.p90)}, {"runs", s.count}}; }

/// "12.3" or "-" for nothing.
std::string cell(const std::optional<double>& v, const char* format = "{:.1f}") {
  return v ? fmt::format(fmt::runtime(format), *v) : std::string("-");
}

std::string percent(double fraction) { return fmt::format("{:.0f} %", 100 * fraction); }

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : separator) + i;
  return s;
}

/// A table cell: no line breaks or pipes inside.
std::string escaped(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

Interval wilson_interval(int successes, int runs, double z) {
  if (successes < 0 || runs < 0 || successes > runs)
    throw std::invalid_argument(fmt::format("wilson_interval: {} successes in {} runs", successes, runs));
  if (runs == 0) return {0.0, 1.0};
  const double n = runs, p = successes / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

std::optional<double> percentile(std::vector<double> values, double p) {
  if (!(p >= 0 && p <= 100)) throw std::invalid_argument(fmt::format("percentile: p = {} is not in [0, 100]", p));
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const double rank = p / 100 * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(rank));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (rank - static_cast<double>(below)) * (values[above] - values[below]);
}

std::vector<int> parse_seeds(const std::string& spec) {
  std::vector<int> seeds;
  auto bad = [&spec](const std::string& why) {
    return std::invalid_argument(fmt::format("seeds '{}': {} (expected A-B, or a list like 1,4,7-9)", spec, why));
  };
  auto to_int = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) throw bad("'" + s + "' is not a number");
    if (s.size() > 9) throw bad("'" + s + "' is too large");
    return std::stoi(s);
  };
  std::size_t start = 0;
  while (start <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string item = spec.substr(start, comma - start);
    if (const auto dash = item.find('-'); dash != std::string::npos) {
      const int a = to_int(item.substr(0, dash)), b = to_int(item.substr(dash + 1));
      if (b < a) throw bad(fmt::format("{} comes after {}", a, b));
      if (b - a >= 100000) throw bad("more than 100000 seeds in one range");
      for (int i = a; i <= b; ++i) seeds.push_back(i);
    } else {
      seeds.push_back(to_int(item));
    }
    start = comma + 1;
  }
  std::sort(seeds.begin(), seeds.end());
  if (std::adjacent_find(seeds.begin(), seeds.end()) != seeds.end()) throw bad("a seed is given twice");
  return seeds;
}

RunOutcome make_outcome(int seed, std::string run_dir, const std::optional<json>& result,
                        const std::optional<json>& compose) {
  RunOutcome o;
  o.seed = seed;
  o.run_dir = std::move(run_dir);
  auto add = [&o](const std::string& reason) {
    if (std::find(o.reasons.begin(), o.reasons.end(), reason) == o.reasons.end()) o.reasons.push_back(reason);
  };
  if (compose) {
    o.compose_reason = text(*compose, "reason");
    o.wall_time_s = number(*compose, "wall_time_s");
    o.time_limit_s = number(*compose, "time_limit_s");
  }
  bool judged_success = false;
  if (result) {
    const json& r = *result;
    o.judged = true;
    judged_success = r.is_object() && r.value("success", false) == true;
    o.jars_placed = integer(r, "jars_placed", 0);
    o.jars_total = integer(r, "jars_total", r.contains("jars") && r["jars"].is_array() ? int(r["jars"].size()) : 0);
    o.contacts = integer(r, "collisions", r.contains("contacts") && r["contacts"].is_array() ? int(r["contacts"].size()) : 0);
    o.sim_time_s = number(r, "sim_time_s");
    if (!o.wall_time_s) o.wall_time_s = number(r, "wall_time_s");
    if (r.contains("lower_bound_s")) o.lower_bound_s = number(r["lower_bound_s"], "total");
    bool listed = false;
    if (r.contains("failures") && r["failures"].is_array())
      for (const auto& f : r["failures"]) {
        const std::string reason = f.is_object() ? text(f, "reason") : std::string();
        add(reason.empty() ? "unknown" : reason);
        const std::string detail = f.is_object() ? text(f, "detail") : std::string();
        if (!detail.empty()) o.details.push_back((reason.empty() ? "unknown" : reason) + ": " + detail);
        listed = true;
      }
    // A judge of before the failures list: the jars are what it judged.
    if (!judged_success && !listed && o.jars_placed < o.jars_total) add("jar_not_placed");
  }
  const std::string& c = o.compose_reason;
  if (c == "crash" || c == "time_limit" || c == "wall_timeout" || c == "interrupted") {
    add(c);
    if (const auto detail = text(*compose, "detail"); !detail.empty()) o.details.push_back(c + ": " + detail);
  }
  if (c == "tree_failed" && o.reasons.empty()) add("tree_failed");
  if (!result) {
    if (!compose) {
      add("crash");
      o.details.push_back("crash: neither result.json nor compose.json was written");
    } else if (o.reasons.empty()) {
      add("no_result");
    }
  }
  o.success = judged_success && o.reasons.empty() && (!compose || c == "ok");
  if (!o.success && o.reasons.empty()) add(compose && c != "ok" && !c.empty() ? c : "unexplained");
  return o;
}

std::string last_tree_failure(const std::string& driver_log) {
  std::string last;
  std::istringstream in(driver_log);
  for (std::string line; std::getline(in, line);) {
    if (line.find("[warning]") == std::string::npos) continue;
    // "[time] [tiago_bt] [warning] bt: t = 51.9 s: Place failed: ..."
    auto at = line.find("[warning]") + 9;
    if (const auto t = line.find(" s: ", at); line.find("t = ", at) != std::string::npos && t != std::string::npos)
      at = t + 4;
    std::string message = line.substr(at);
    message.erase(0, message.find_first_not_of(' '));
    if (message.rfind("tiago_bt:", 0) == 0) continue;  // its own summary, not a cause
    last = message;
  }
  const std::string out = text::numbers_as_hash(last);
  return out.size() > 120 ? out.substr(0, 117) + "..." : out;
}

RunOutcome read_run(int seed, const std::filesystem::path& dir) {
  auto o = make_outcome(seed, dir.string(), read_json(dir / "result.json"), read_json(dir / "compose.json"));
  if (std::ifstream f(dir / "driver.log"); f) {
    std::stringstream text;
    text << f.rdbuf();
    o.tree_failure = last_tree_failure(text.str());
  }
  return o;
}

BatchSummary summarise(std::vector<RunOutcome> runs, BatchInfo info) {
  std::sort(runs.begin(), runs.end(), [](const RunOutcome& a, const RunOutcome& b) { return a.seed < b.seed; });
  BatchSummary s;
  s.info = std::move(info);
  s.runs = static_cast<int>(runs.size());
  std::vector<double> sim, wall, ratio;
  std::map<std::string, int> failures, tree_failures;
  for (const auto& r : runs) {
    s.successes += r.success;
    s.jars_placed_total += r.jars_placed;
    s.jars_total += r.jars_total;
    s.judged += r.judged;
    s.contacts_total += r.contacts;
    if (r.sim_time_s) sim.push_back(*r.sim_time_s);
    if (r.wall_time_s) wall.push_back(*r.wall_time_s);
    if (r.sim_time_s && r.lower_bound_s && *r.lower_bound_s > 0) ratio.push_back(*r.sim_time_s / *r.lower_bound_s);
    if (!r.success) {
      for (const auto& reason : r.reasons) ++failures[reason];
      if (!r.tree_failure.empty()) ++tree_failures[r.tree_failure];
    }
  }
  s.success_rate = s.runs > 0 ? static_cast<double>(s.successes) / s.runs : 0.0;
  s.success_rate_ci95 = wilson_interval(s.successes, s.runs);
  s.sim_time_s = spread(sim);
  s.wall_time_s = spread(wall);
  s.sim_over_lower_bound = spread(ratio);
  auto by_count = [](const std::map<std::string, int>& counts) {
    std::vector<std::pair<std::string, int>> v(counts.begin(), counts.end());
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    return v;
  };
  s.failures = by_count(failures);
  s.tree_failures = by_count(tree_failures);
  if (s.info.wall_time_s && *s.info.wall_time_s > 0) s.runs_per_hour = s.runs * 3600.0 / *s.info.wall_time_s;
  s.per_run = std::move(runs);
  return s;
}

json to_json(const BatchSummary& s) {
  json j;
  j["level"] = s.info.level;
  j["tree"] = s.info.tree;
  j["seeds"] = s.info.seeds;
  j["jobs"] = s.info.jobs;
  j["runs"] = s.runs;
  j["successes"] = s.successes;
  j["success_rate"] = s.success_rate;
  j["success_rate_ci95"] = {s.success_rate_ci95.low, s.success_rate_ci95.high};
  j["jars_placed_total"] = s.jars_placed_total;
  j["jars_total"] = s.jars_total;
  j["runs_judged"] = s.judged;
  j["contacts_total"] = s.contacts_total;
  j["sim_time_s"] = to_json(s.sim_time_s);
  j["wall_time_s"] = to_json(s.wall_time_s);
  j["sim_over_lower_bound"] = to_json(s.sim_over_lower_bound);
  j["failures"] = json::object();
  for (const auto& [reason, n] : s.failures) j["failures"][reason] = n;
  j["tree_failures"] = json::object();
  for (const auto& [message, n] : s.tree_failures) j["tree_failures"][message] = n;
  j["runs_per_hour"] = to_json(s.runs_per_hour);
  j["batch_wall_time_s"] = to_json(s.info.wall_time_s);
  j["per_run"] = json::array();
  for (const auto& r : s.per_run)
    j["per_run"].push_back({{"seed", r.seed},
                            {"success", r.success},
                            {"reasons", r.reasons},
                            {"details", r.details},
                            {"jars_placed", r.jars_placed},
                            {"jars_total", r.jars_total},
                            {"contacts", r.contacts},
                            {"sim_time_s", to_json(r.sim_time_s)},
                            {"wall_time_s", to_json(r.wall_time_s)},
                            {"lower_bound_s", to_json(r.lower_bound_s)},
                            {"time_limit_s", to_json(r.time_limit_s)},
                            {"compose_reason", r.compose_reason},
                            {"tree_failure", r.tree_failure},
                            {"run_dir", r.run_dir}});
  return j;
}

std::string progress_line(const RunOutcome& r) {
  std::string line = fmt::format("seed {}: {}", r.seed, r.success ? "ok" : "FAIL");
  if (!r.reasons.empty()) line += " (" + joined(r.reasons, ", ") + ")";
  if (r.judged) line += fmt::format(", {} of {} jars", r.jars_placed, r.jars_total);
  if (!r.compose_reason.empty() && r.compose_reason != "ok") line += ", run ended: " + r.compose_reason;
  line += fmt::format(", sim {} s, wall {} s", cell(r.sim_time_s), cell(r.wall_time_s));
  return line;
}

std::string headline(const BatchSummary& s) {
  std::string line = fmt::format("level {}, seeds {}: {} of {} runs succeeded ({}, 95 % CI {}-{}); {} of {} jars placed; "
                                 "{} contacts",
                                 s.info.level, s.info.seeds.empty() ? "-" : s.info.seeds, s.successes, s.runs,
                                 percent(s.success_rate), percent(s.success_rate_ci95.low),
                                 percent(s.success_rate_ci95.high), s.jars_placed_total, s.jars_total,
                                 s.contacts_total);
  if (s.sim_time_s.median) line += fmt::format("; median sim time {:.1f} s", *s.sim_time_s.median);
  if (s.runs_per_hour) line += fmt::format("; {:.1f} runs per hour", *s.runs_per_hour);
  return line;
}

std::string to_markdown(const BatchSummary& s) {
  std::string md = fmt::format("# Batch evaluation: level {}, seeds {}\n\n", s.info.level, s.info.seeds);
  md += fmt::format("Tree `{}`, {} runs, {} job(s) in parallel", s.info.tree, s.runs, s.info.jobs);
  if (s.info.wall_time_s) md += fmt::format(", {:.0f} s of wall time for the batch", *s.info.wall_time_s);
  md += ".\n\n| figure | value |\n|---|---|\n";
  md += fmt::format("| success rate | {} of {} = {} (95 % Wilson interval {} to {}) |\n", s.successes, s.runs,
                    percent(s.success_rate), percent(s.success_rate_ci95.low), percent(s.success_rate_ci95.high));
  md += fmt::format("| jars placed | {} of {} (in the {} runs with a result.json) |\n", s.jars_placed_total,
                    s.jars_total, s.judged);
  md += fmt::format("| robot contacts (all runs) | {} |\n", s.contacts_total);
  auto row = [&md](const char* name, const Spread& v, const char* unit) {
    md += fmt::format("| {} (median, p90) | {}, {}{} ({} runs with a value) |\n", name, cell(v.median, "{:.2f}"),
                      cell(v.p90, "{:.2f}"), unit, v.count);
  };
  row("simulated time", s.sim_time_s, " s");
  row("wall time of a run", s.wall_time_s, " s");
  row("simulated time over the judge's lower bound", s.sim_over_lower_bound, "");
  md += fmt::format("| throughput | {} runs per hour |\n\n", cell(s.runs_per_hour));

  md += "## Failures\n\n";
  if (s.failures.empty()) {
    md += "None.\n\n";
  } else {
    md += "A failed run counts once for each distinct reason it has, so the counts can add up to more than the "
          "failed runs.\n\n| reason | runs |\n|---|---|\n";
    for (const auto& [reason, n] : s.failures) md += fmt::format("| {} | {} |\n", reason, n);
    md += "\n";
  }

  if (!s.tree_failures.empty()) {
    md += "## What the tree said last in the failed runs\n\nThe cause behind the outcome: tiago_bt's last "
          "warning (driver.log), numbers as #.\n\n| the tree's last failure | runs |\n|---|---|\n";
    for (const auto& [message, n] : s.tree_failures) md += fmt::format("| {} | {} |\n", message, n);
    md += "\n";
  }

  md += "## Runs\n\nSimulated time from the judge (result.json); wall time of compose's whole run, start-up "
        "included; run ended: how compose ended (compose.json).\n\n| seed | result | reasons | run ended | jars placed "
        "| contacts | sim time (s) | lower bound (s) | wall time (s) | run folder |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : s.per_run)
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", r.seed, r.success ? "ok" : "FAIL",
                      escaped(r.reasons.empty() ? "-" : joined(r.reasons, ", ")),
                      escaped(r.compose_reason.empty() ? "-" : r.compose_reason),
                      r.judged ? fmt::format("{} of {}", r.jars_placed, r.jars_total) : std::string("-"),
                      r.judged ? std::to_string(r.contacts) : std::string("-"), cell(r.sim_time_s),
                      cell(r.lower_bound_s), cell(r.wall_time_s), escaped(r.run_dir));
  bool any_details = false;
  for (const auto& r : s.per_run) any_details = any_details || (!r.success && !r.details.empty());
  if (any_details) {
    md += "\n## What went wrong, run by run\n\n";
    constexpr std::size_t kShown = 5;
    for (const auto& r : s.per_run) {
      if (r.success || r.details.empty()) continue;
      const std::vector<std::string> shown(r.details.begin(),
                                           r.details.begin() + std::min(kShown, r.details.size()));
      md += fmt::format("- seed {}: {}", r.seed, escaped(joined(shown, "; ")));
      if (r.details.size() > kShown) md += fmt::format(" (and {} more in its result.json)", r.details.size() - kShown);
      md += "\n";
    }
  }
  return md;
}

}  // namespace tiago::eval
