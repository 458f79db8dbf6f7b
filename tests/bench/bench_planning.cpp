// bench_planning: the planners on the kitchen's configuration space (from
// the world file, 2.5 cm cells, default inflation). Two parts on one set of
// seeded start/goal pairs on the room's floor:
//  - A*'s planning time as the service runs it (Planner::plan, cost weight
//    2: search, line-of-sight shortening and taut pulling), the median of
//    repeated calls per query;
//  - path lengths on the same free space with no cost gradient: A* with
//    cost weight 0 (after its shortening and taut pulling) against each
//    OMPL planner with a fixed time budget (after OMPL's simplification).
// Progress on stderr; a table and FIGURE lines on stdout (DESIGN.md).
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"
#include "services/mapping/cspace.hpp"
#include "services/planning/ompl_planner.hpp"
#include "services/planning/planner.hpp"
#include "tests/bench/stats.hpp"
#include "tests/eval/world_raster.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace tiago;
using namespace tiago::planning;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

using stats::percentile;

double median(std::vector<double> v) { return percentile(std::move(v), 0.5); }

/// The room's floor: the traversable cells joined to `from` by side steps.
/// That is exactly what A* reaches, since its diagonal steps need both side
/// cells free. Empty when `from` itself is not traversable.
std::vector<char> floor_cells(const grid::OccupancyGrid& cs, const Traversability& trav, grid::Cell from) {
  std::vector<char> floor(cs.info.size(), 0);
  if (!trav.free(cs, from)) return floor;
  std::vector<grid::Cell> stack{from};
  floor[static_cast<std::size_t>(cs.info.index(from))] = 1;
  while (!stack.empty()) {
    const grid::Cell c = stack.back();
    stack.pop_back();
    for (const grid::Cell n : {grid::Cell{c.x + 1, c.y}, grid::Cell{c.x - 1, c.y}, grid::Cell{c.x, c.y + 1},
                               grid::Cell{c.x, c.y - 1}}) {
      if (!trav.free(cs, n)) continue;
      auto& f = floor[static_cast<std::size_t>(cs.info.index(n))];
      if (f) continue;
      f = 1;
      stack.push_back(n);
    }
  }
  return floor;
}

/// The dearest cspace value on the cells the segment a-b crosses (the least
/// cost cap segment_free accepts it under); 100 when it is blocked.
int segment_cost(const grid::OccupancyGrid& cs, const Traversability& trav, const Eigen::Vector2d& a,
                 const Eigen::Vector2d& b) {
  if (!trav.segment_free(cs, a, b)) return 100;
  int lo = 0, hi = 99;  // segment_free(.., hi) holds
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    if (trav.segment_free(cs, a, b, mid))
      hi = mid;
    else
      lo = mid + 1;
  }
  return hi;
}

/// The dearest cell a path crosses; 100 if a segment is blocked.
int path_cost(const grid::OccupancyGrid& cs, const Traversability& trav, const Waypoints& p) {
  int worst = 0;
  for (std::size_t k = 1; k < p.size(); ++k) worst = std::max(worst, segment_cost(cs, trav, p[k - 1], p[k]));
  return worst;
}

bool path_valid(const grid::OccupancyGrid& cs, const Traversability& trav, const Waypoints& p) {
  for (std::size_t k = 1; k < p.size(); ++k)
    if (!trav.segment_free(cs, p[k - 1], p[k])) return false;
  return true;
}

void print_path(const char* label, const Waypoints& p) {
  std::printf("  %-26s %6.3f m, %2zu points:", label, length(p), p.size());
  for (const auto& q : p) std::printf(" (%.3f, %.3f)", q.x(), q.y());
  std::printf("\n");
}

struct Query {
  Eigen::Vector2d start, goal;
};

/// One planner's answer to one query.
struct Run {
  bool solved{false};
  double ms{0};  ///< median over repetitions for A*, the one call for OMPL
  double length{0};
  std::size_t expanded{0};
  Waypoints path;
};

struct Row {
  explicit Row(std::string n) : name(std::move(n)) {}
  std::string name;
  int solved{0}, tried{0};
  std::vector<double> ms, length, ratio;  ///< ratio: length / A* (cost weight 0), over solved queries
};

void print_row(const Row& r) {
  const std::string success = std::to_string(r.solved) + "/" + std::to_string(r.tried);
  std::printf("%-22s %9s %10.3f %10.3f %16.3f %20.3f\n", r.name.c_str(), success.c_str(), median(r.ms),
              percentile(r.ms, 0.95), median(r.length), median(r.ratio));
}

/// Times `repeat` calls of planner.plan and returns the median, with the
/// last call's path.
/// A*'s configuration with no cost gradient: the shortest path on the free cells.
AStarConfig flat_astar() {
  AStarConfig c;
  c.cost_weight = 0;
  return c;
}

Run time_astar(Planner& planner, const grid::OccupancyGrid& cs, const Query& q, int repeat) {
  Run run;
  std::vector<double> ms;
  PlanOutcome out;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = Clock::now();
    out = planner.plan(cs, PlanRequest{.start = q.start, .goal = q.goal});
    ms.push_back(1000 * seconds_since(t0));
  }
  run.solved = out.error == PlanError::kOk;
  run.ms = median(ms);
  run.length = out.length;
  run.expanded = out.expanded;
  run.path = out.path;
  return run;
}

int bench(int n_queries, int repeat, std::uint32_t seed, double ompl_time, int ompl_queries, double min_distance,
          bool per_query, int show_longer) {
  const auto t_begin = Clock::now();
  init_ompl(seed);
  const auto& ompl_names = ompl_planner_names();

  const auto cs = eval::perfect_cspace(sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"));
  const Traversability trav;  // what Planner and plan_with_ompl use by default
  const auto floor = floor_cells(cs, trav, cs.info.cell_of({0, 0}));
  const auto floor_count = std::count(floor.begin(), floor.end(), 1);
  std::size_t traversable = 0;
  for (const auto v : cs.data) traversable += trav.free(v);
  log::info("kitchen cspace {}x{} cells at {} m in {:.2f} s: {} traversable, {} of them on the floor reachable from "
            "(0, 0)",
            cs.info.width, cs.info.height, cs.info.resolution, seconds_since(t_begin), traversable, floor_count);
  if (floor_count == 0) {
    log::error("the robot's start (0, 0) is not traversable in the configuration space");
    return 1;
  }

  // Start/goal pairs: uniform points on the floor, far enough apart, that
  // both A* configurations connect.
  Planner service;  // the service's configuration: cost weight 2
  PlannerConfig flat_config;
  flat_config.astar = flat_astar();
  Planner flat(flat_config);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(cs.info.origin.x(), cs.info.max().x());
  std::uniform_real_distribution<double> uy(cs.info.origin.y(), cs.info.max().y());
  auto on_floor = [&] {
    while (true) {
      const Eigen::Vector2d p(ux(rng), uy(rng));
      const grid::Cell c = cs.info.cell_of(p);
      if (cs.info.contains(c) && floor[static_cast<std::size_t>(cs.info.index(c))] && trav.free(cs, c)) return p;
    }
  };
  std::vector<Query> queries;
  int draws = 0;
  while (static_cast<int>(queries.size()) < n_queries) {
    if (++draws > 100000) {
      log::error("found only {} pairs at least {} m apart in {} draws", queries.size(), min_distance, draws - 1);
      return 1;
    }
    const Query q{on_floor(), on_floor()};
    if ((q.goal - q.start).norm() < min_distance) continue;
    if (service.plan(cs, {q.start, q.goal}).error != PlanError::kOk) continue;
    if (flat.plan(cs, {q.start, q.goal}).error != PlanError::kOk) continue;
    queries.push_back(q);
  }
  log::info("{} queries (seed {}) from {} draws, straight-line distance {:.2f} to {:.2f} m", queries.size(), seed,
            draws, [&] {
              double d = INFINITY;
              for (const auto& q : queries) d = std::min(d, (q.goal - q.start).norm());
              return d;
            }(),
            [&] {
              double d = 0;
              for (const auto& q : queries) d = std::max(d, (q.goal - q.start).norm());
              return d;
            }());

  // Part 1: A* as the service runs it.
  const auto t_astar = Clock::now();
  std::vector<Run> service_runs, flat_runs;
  for (const auto& q : queries) {
    service_runs.push_back(time_astar(service, cs, q, repeat));
    flat_runs.push_back(time_astar(flat, cs, q, repeat));
    if (shutdown::requested()) return 1;
  }
  log::info("A* timing: {} queries x {} calls x 2 configurations in {:.2f} s", queries.size(), repeat,
            seconds_since(t_astar));

  // Part 2: the OMPL planners on the first queries.
  const int n_ompl = ompl_queries > 0 ? std::min<int>(ompl_queries, static_cast<int>(queries.size()))
                                      : static_cast<int>(queries.size());
  const int optimising = static_cast<int>(std::count_if(ompl_names.begin(), ompl_names.end(),
                                                        [](const std::string& n) { return n != "rrtconnect"; }));
  log::info("OMPL: {} queries x {} planners at {} s; the {} optimising ones use all of it: about {:.1f} s", n_ompl,
            ompl_names.size(), ompl_time, optimising, n_ompl * optimising * ompl_time);
  const auto t_ompl = Clock::now();
  std::vector<std::vector<Run>> ompl_runs(ompl_names.size());  // [planner][query]
  int invalid = 0;
  for (int i = 0; i < n_ompl; ++i) {
    const auto& q = queries[static_cast<std::size_t>(i)];
    std::string line;
    for (std::size_t p = 0; p < ompl_names.size(); ++p) {
      const auto t0 = Clock::now();
      auto r = plan_with_ompl(cs, trav, ompl_names[p], q.start, q.goal, ompl_time);
      Run run;
      run.ms = 1000 * seconds_since(t0);
      run.solved = r.solved;
      if (r.solved) {
        if (!path_valid(cs, trav, r.path)) ++invalid;
        run.length = length(r.path);
        run.path = std::move(r.path);
      }
      line += fmt::format(" {} {}", ompl_names[p], run.solved ? fmt::format("{:.2f} m", run.length) : "failed");
      ompl_runs[p].push_back(std::move(run));
      if (shutdown::requested()) return 1;
    }
    log::info("OMPL query {}/{}: A* {:.2f} m,{}", i + 1, n_ompl, flat_runs[static_cast<std::size_t>(i)].length, line);
  }
  log::info("OMPL comparison in {:.2f} s", seconds_since(t_ompl));
  if (invalid) log::error("{} OMPL paths cross untraversable cells", invalid);

  // Rows of the table.
  Row service_row("astar (weight 2)"), flat_row("astar (weight 0)");
  std::vector<double> expanded;
  for (std::size_t i = 0; i < queries.size(); ++i) {
    const auto& s = service_runs[i];
    ++service_row.tried;
    if (!s.solved) continue;
    ++service_row.solved;
    service_row.ms.push_back(s.ms);
    service_row.length.push_back(s.length);
    service_row.ratio.push_back(s.length / flat_runs[i].length);
    expanded.push_back(static_cast<double>(s.expanded));
  }
  for (int i = 0; i < n_ompl; ++i) {
    const auto& f = flat_runs[static_cast<std::size_t>(i)];
    ++flat_row.tried;
    if (!f.solved) continue;
    ++flat_row.solved;
    flat_row.ms.push_back(f.ms);
    flat_row.length.push_back(f.length);
    flat_row.ratio.push_back(1.0);
  }
  std::vector<Row> ompl_rows;
  for (std::size_t p = 0; p < ompl_names.size(); ++p) {
    Row row(ompl_names[p]);
    for (int i = 0; i < n_ompl; ++i) {
      const auto& r = ompl_runs[p][static_cast<std::size_t>(i)];
      ++row.tried;
      row.ms.push_back(r.ms);  // the time spent, solved or not
      if (!r.solved) continue;
      ++row.solved;
      row.length.push_back(r.length);
      row.ratio.push_back(r.length / flat_runs[static_cast<std::size_t>(i)].length);
    }
    ompl_rows.push_back(std::move(row));
  }
  // A* (weight 0) against the shortest OMPL path of each query.
  struct Versus {
    int query;
    double ratio;
    std::size_t best;  ///< planner index
  };
  std::vector<Versus> versus;
  for (int i = 0; i < n_ompl; ++i) {
    std::size_t best = ompl_names.size();
    for (std::size_t p = 0; p < ompl_names.size(); ++p) {
      const auto& r = ompl_runs[p][static_cast<std::size_t>(i)];
      if (r.solved && (best == ompl_names.size() || r.length < ompl_runs[best][static_cast<std::size_t>(i)].length))
        best = p;
    }
    if (best == ompl_names.size()) continue;
    versus.push_back(
        {i, flat_runs[static_cast<std::size_t>(i)].length / ompl_runs[best][static_cast<std::size_t>(i)].length, best});
  }
  std::vector<double> ratios;
  for (const auto& v : versus) ratios.push_back(v.ratio);
  const auto longer = std::count_if(versus.begin(), versus.end(), [](const Versus& v) { return v.ratio > 1.0 + 1e-9; });

  if (per_query) {
    std::printf("%3s %17s %17s %6s %9s %9s %9s", "q", "start", "goal", "dist", "A*2 ms", "A*2 m", "A*0 m");
    for (const auto& n : ompl_names) std::printf(" %10s", (n + " m").c_str());
    std::printf(" %8s\n", "A*0/best");
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const auto& q = queries[i];
      std::printf("%3zu (%6.2f, %6.2f) (%6.2f, %6.2f) %6.2f %9.3f %9.3f %9.3f", i, q.start.x(), q.start.y(), q.goal.x(),
                  q.goal.y(), (q.goal - q.start).norm(), service_runs[i].ms, service_runs[i].length,
                  flat_runs[i].length);
      for (std::size_t p = 0; p < ompl_names.size(); ++p) {
        if (static_cast<int>(i) >= n_ompl) std::printf(" %10s", "");
        else if (ompl_runs[p][i].solved) std::printf(" %10.3f", ompl_runs[p][i].length);
        else std::printf(" %10s", "failed");
      }
      const auto v = std::find_if(versus.begin(), versus.end(), [&](const Versus& x) { return x.query == static_cast<int>(i); });
      if (v != versus.end()) std::printf(" %8.3f", v->ratio);
      std::printf("\n");
    }
    std::printf("\n");
  }

  if (show_longer > 0) {
    // The queries where A* (weight 0) is furthest above the best OMPL path,
    // its path rebuilt step by step with the same calls Planner::plan makes.
    auto worst = versus;
    std::sort(worst.begin(), worst.end(), [](const Versus& a, const Versus& b) { return a.ratio > b.ratio; });
    AStar search(flat_astar());
    int shown = 0;
    for (const auto& v : worst) {
      if (shown >= show_longer || v.ratio <= 1.0 + 1e-9) break;
      ++shown;
      const auto i = static_cast<std::size_t>(v.query);
      const auto& q = queries[i];
      const auto& best = ompl_runs[v.best][i];
      const auto found = search.search(cs, cs.info.cell_of(q.start), cs.info.cell_of(q.goal));
      if (!found) continue;
      Waypoints cells;
      for (const auto& c : found->cells) cells.push_back(cs.info.centre(c));
      const Waypoints shortened = shorten(cs, trav, found->cells, q.start, q.goal);
      Waypoints taut = shortened, tauter = shortened;
      pull_taut(cs, trav, taut, 100, flat.config().taut_passes);
      pull_taut(cs, trav, tauter, 100, 1000);
      std::printf("query %zu: A* (weight 0) %.3f m is %.1f%% longer than %s's %.3f m; straight line %.3f m\n", i,
                  flat_runs[i].length, 100 * (v.ratio - 1), ompl_names[v.best].c_str(), best.length,
                  (q.goal - q.start).norm());
      std::printf("  A* grid path: %zu cells, %.3f m along the cells; after line-of-sight shortening %.3f m (%zu "
                  "points); after %d taut passes %.3f m; after 1000 passes %.3f m\n",
                  found->cells.size(), found->cost, length(shortened), shortened.size(),
                  flat.config().taut_passes, length(taut), length(tauter));
      std::printf("  dearest cspace cell crossed: A* %d, %s %d\n", path_cost(cs, trav, flat_runs[i].path),
                  ompl_names[v.best].c_str(), path_cost(cs, trav, best.path));
      print_path("A* (weight 0), planner", flat_runs[i].path);
      print_path("A*, shortened only", shortened);
      print_path((ompl_names[v.best] + ", simplified").c_str(), best.path);
      std::printf("\n");
    }
  }

  std::printf("%-22s %9s %10s %10s %16s %20s\n", "planner", "success", "median ms", "p95 ms", "median length m",
              "median length / A*");
  print_row(service_row);
  print_row(flat_row);
  for (const auto& r : ompl_rows) print_row(r);
  std::printf("astar (weight 2): the service's A* (search, shortening, taut pulling), all %zu queries, each the "
              "median of %d calls; median %.0f cells expanded\n",
              queries.size(), repeat, median(expanded));
  std::printf("other rows: the first %d queries, on the same cells with no cost gradient; OMPL at %.2f s a plan, its "
              "times include failures\n",
              n_ompl, ompl_time);
  std::printf("median length / A*: per query, against A* (weight 0); p95: interpolated between order statistics\n");
  std::printf("A* (weight 0) against the shortest OMPL path per query: %zu queries compared, %d skipped (no OMPL "
              "planner solved them), A* longer in %ld\n",
              versus.size(), n_ompl - static_cast<int>(versus.size()), static_cast<long>(longer));

  const double astar_median = median(service_row.ms), astar_p95 = percentile(service_row.ms, 0.95);
  const double ratio = median(ratios);
  std::printf("FIGURE astar_median_ms %.3f ms\n", astar_median);
  std::printf("  target: under 2 ms (%s)\n", astar_median < 2.0 ? "met" : "missed");
  std::printf("FIGURE astar_p95_ms %.3f ms\n", astar_p95);
  std::printf("FIGURE astar_vs_ompl_length_ratio %.4f ratio\n", ratio);
  std::printf("  target: at most 1.0 (%s)\n", ratio <= 1.0 ? "met" : "missed");
  for (const auto& r : ompl_rows)
    std::printf("FIGURE %s_success_rate %.3f ratio\n", r.name.c_str(),
                r.tried ? static_cast<double>(r.solved) / r.tried : 0.0);
  std::printf("wall time %.1f s (target under 40 s)\n", seconds_since(t_begin));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"A* and the OMPL planners on the kitchen's configuration space: A*'s planning time, and path lengths "
               "against OMPL on the same free space."};
  int queries = 24, repeat = 20, ompl_queries = 20, show_longer = 0;
  std::uint32_t seed = 1;
  double ompl_time = 0.5, min_distance = 1.0;
  bool per_query = false;
  app.add_option("--queries", queries, "start/goal pairs on the kitchen floor (20 or more for the figures)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--seed", seed, "seed of the pair sampler and of OMPL");
  app.add_option("--repeat", repeat, "A* calls per query; its time is their median")->check(CLI::Range(1, 10000));
  app.add_option("--ompl-time", ompl_time, "time budget of each OMPL plan, s")->check(CLI::Range(0.01, 60.0));
  app.add_option("--ompl-queries", ompl_queries,
                 "how many of the queries (the first ones) the OMPL planners get; 0: all")
      ->check(CLI::Range(0, 1000));
  app.add_option("--min-distance", min_distance, "least straight-line distance from start to goal, m")
      ->check(CLI::Range(0.0, 10.0));
  app.add_flag("--per-query", per_query, "also print each query's ends, times and lengths");
  app.add_option("--show-longer", show_longer,
                 "print the waypoints of the N queries where A* is furthest above the best OMPL path")
      ->check(CLI::Range(0, 1000));
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("bench_planning", [&] {
    if (queries < 20) log::warn("{} queries: fewer than 20, the figures are not comparable with a default run", queries);
    return bench(queries, repeat, seed, ompl_time, ompl_queries, min_distance, per_query, show_longer);
  });
}
