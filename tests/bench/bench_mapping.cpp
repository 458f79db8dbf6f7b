// bench_mapping: tiago_mapping's work per scan on the kitchen (Google
// Benchmark): folding one 667-beam lidar sweep into the 2.5 cm occupancy
// grid, and inflating the map into the configuration space. The sweeps are
// ray cast in the world file at 40 seeded poses on the room's floor (the
// grid covers the world's bounds and does not need to grow).
// Prints FIGURE lines of the medians after the table.
#include "services/mapping/cspace.hpp"
#include "services/mapping/occupancy_mapper.hpp"
#include "services/planning/astar.hpp"
#include "simulator/sensors.hpp"
#include "tests/eval/world_raster.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <random>

namespace {

using namespace tiago;

struct Sweep {
  mapping::Pose2 lidar;
  mapping::Scan scan;
};

struct Fixture {
  sim::World world = sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  robot::RobotDescription robot = robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml");
  std::vector<Sweep> sweeps;
  mapping::MapperConfig config;
  grid::OccupancyGrid map;

  Fixture() {
    const auto scene = sim::make_world_scene(world);
    // Poses on the room's floor: where A* reaches from the start.
    const auto floor = eval::perfect_cspace(world);
    planning::AStar reach;
    const grid::Cell start = floor.info.cell_of({world.robot_start.x, world.robot_start.y});
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> ux(world.min.x(), world.max.x()), uy(world.min.y(), world.max.y()),
        uyaw(-M_PI, M_PI);
    const auto& l = robot.lidar;
    while (sweeps.size() < 40) {
      const Eigen::Vector2d p(ux(rng), uy(rng));
      if (floor.at_or(floor.info.cell_of(p), 100) != 0 || !reach.search(floor, start, floor.info.cell_of(p))) continue;
      Sweep s;
      s.lidar = {p.x(), p.y(), uyaw(rng)};
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translate(Eigen::Vector3d(p.x(), p.y(), eval::kLidarHeight));
      T.rotate(Eigen::AngleAxisd(s.lidar.yaw, Eigen::Vector3d::UnitZ()));
      s.scan.angle_min = -l.field_of_view / 2;
      s.scan.angle_increment = l.field_of_view / (l.beams - 1);
      s.scan.range_min = l.range_min;
      s.scan.range_max = l.range_max;
      s.scan.ranges = sim::scan_lidar(scene.scene, l, T, rng);
      sweeps.push_back(std::move(s));
    }
    config.min = world.min;
    config.max = world.max;
    mapping::OccupancyMapper m(config);
    for (const auto& s : sweeps) m.integrate(s.lidar, s.scan);
    map = m.occupancy();
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_IntegrateScan(benchmark::State& state) {
  auto& f = fixture();
  mapping::OccupancyMapper m(f.config);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& s = f.sweeps[i++ % f.sweeps.size()];
    m.integrate(s.lidar, s.scan);
  }
  state.counters["cells_per_s"] =
      benchmark::Counter(static_cast<double>(m.cells_updated()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_IntegrateScan)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_InflateKitchenMap(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(mapping::inflate(f.map, mapping::InflationConfig{}));
  state.SetLabel(std::to_string(f.map.info.width) + "x" + std::to_string(f.map.info.height) + " cells");
}
BENCHMARK(BM_InflateKitchenMap)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

/// Collects the medians to print them as FIGURE lines at the end.
class FigureReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs) {
      if (r.aggregate_name != "median") continue;
      const auto name = r.benchmark_name();
      if (name.find("BM_IntegrateScan") == 0) {
        std::snprintf(line_[0], sizeof line_[0], "FIGURE mapping_scan_us %.1f us", r.GetAdjustedRealTime());
        const auto it = r.counters.find("cells_per_s");
        if (it != r.counters.end())
          std::snprintf(line_[1], sizeof line_[1], "FIGURE mapping_cells_per_s %.3g cells/s", it->second.value);
      }
      if (name.find("BM_InflateKitchenMap") == 0)
        std::snprintf(line_[2], sizeof line_[2], "FIGURE cspace_inflate_ms %.2f ms", r.GetAdjustedRealTime());
    }
  }
  void print_figures() const {
    for (const auto& l : line_)
      if (l[0]) std::printf("%s\n", l);
  }

 private:
  char line_[3][96] = {};
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  FigureReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_figures();
  benchmark::Shutdown();
  return 0;
}
