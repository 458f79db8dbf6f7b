// bench_raycast: the ray-cast sensors on the kitchen at the start pose
// (Google Benchmark). Prints FIGURE lines of the medians after the table.
#include "simulator/sensors.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>

namespace {

using namespace tiago;

struct Fixture {
  sim::World world = sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  robot::RobotDescription robot = robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml");
  sim::WorldScene scene = sim::make_world_scene(world);
  Eigen::Isometry3d camera = [] {
    // The head camera at the start pose, looking at the counter, tilted down.
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(0.22, 0.0, 1.07));
    T.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()));
    return T;
  }();
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_CameraFrame(benchmark::State& state) {
  auto& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(sim::render_rgbd(f.scene, f.robot.camera, f.camera));
  state.SetLabel(std::to_string(f.robot.camera.width) + "x" + std::to_string(f.robot.camera.height));
}
BENCHMARK(BM_CameraFrame)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_LidarScan(benchmark::State& state) {
  auto& f = fixture();
  std::mt19937 rng(1);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(0.202, 0, 0.0945));
  for (auto _ : state) benchmark::DoNotOptimize(sim::scan_lidar(f.scene.scene, f.robot.lidar, T, rng));
}
BENCHMARK(BM_LidarScan)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

/// Collects the medians to print them as FIGURE lines at the end.
class FigureReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const auto& r : runs)
      if (r.aggregate_name == "median") medians_.emplace_back(r.benchmark_name(), r.GetAdjustedRealTime());
  }
  void print_figures() const {
    for (const auto& [name, t] : medians_) {
      if (name.find("BM_CameraFrame") == 0) std::printf("FIGURE camera_frame_median_ms %.2f ms\n", t);
      if (name.find("BM_LidarScan") == 0) std::printf("FIGURE lidar_scan_median_us %.1f us\n", t);
    }
  }

 private:
  std::vector<std::pair<std::string, double>> medians_;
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
