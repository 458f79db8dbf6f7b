// The services as a user starts them, with input that is wrong: each
// refuses at start-up with exit code 2 and a message that names the file
// and the key, rather than running on a value it cannot honour.
#include "common/grid/grid.hpp"
#include "services/mapping/map_io.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace tiago {
namespace {

using namespace std::chrono_literals;

struct Refusal {
  std::optional<int> code;
  std::string log;
};

/// Runs `program` with `args` until it exits (at most 30 s).
Refusal run(const std::string& program, const std::vector<std::string>& args, const std::string& name) {
  std::vector<std::string> argv{program};
  argv.insert(argv.end(), args.begin(), args.end());
  const auto log = test::temp_log(name);
  test::ChildProcess p(argv, test::dds_env(test::test_domain(88)), log);
  Refusal r;
  r.code = p.wait(30s);
  r.log = test::read_file(log);
  return r;
}

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("bad_input_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const auto path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(BadInput, AnInfiniteSpeedLimitIsRefusedThoughItIsAtLeastItsMinimum) {
  // max_wheel_speed is checked "at least 0": .inf passed that, and the
  // follower then asked the wheels for their own limit everywhere.
  const auto file = write("navigation.yaml", "max_wheel_speed: .inf\n");
  const auto r = run(TIAGO_NAVIGATION, {"--config", file, "--no-lockstep"}, "bad_nav_inf");
  EXPECT_EQ(r.code, std::optional<int>(2)) << r.log;
  EXPECT_NE(r.log.find(file + ": max_wheel_speed: expected a finite number, got '.inf'"), std::string::npos) << r.log;
}

TEST_F(BadInput, ANotANumberIsRefusedWhereNoRangeIsChecked) {
  const auto file = write("sim.yaml", "command_timeout: .nan\n");
  const auto r = run(TIAGO_SIM, {"--config", file, "--no-camera"}, "bad_sim_nan");
  EXPECT_EQ(r.code, std::optional<int>(2)) << r.log;
  EXPECT_NE(r.log.find(file + ": command_timeout: expected a finite number, got '.nan'"), std::string::npos) << r.log;
}

TEST_F(BadInput, AJarAtNotANumberInAWorldFileIsRefusedByName) {
  const auto world = write("world.yaml", "jars: [{name: honey_jar, position: [1.8, .nan, 0.9]}]\n");
  const auto r = run(TIAGO_SIM, {"--world", world, "--no-camera"}, "bad_world_nan");
  EXPECT_EQ(r.code, std::optional<int>(2)) << r.log;
  EXPECT_NE(r.log.find(world + ": jars[0].position[1]: expected a finite number, got '.nan' (in 'honey_jar')"),
            std::string::npos)
      << r.log;
}

TEST_F(BadInput, AMapOfAnotherResolutionIsRefusedAndNotReadAtTheConfiguredOne) {
  // A 2 x 1 m room at 5 cm a cell, saved as map_server files; mapping is
  // configured for 2.5 cm.
  grid::OccupancyGrid map(grid::covering({0, 0}, {2, 1}, 0.05), grid::kFree);
  const auto yaml = dir_ / "coarse.yaml";
  mapping::save_map(map, yaml);
  const auto r = run(TIAGO_MAPPING, {"--load", yaml.string(), "--no-lockstep"}, "bad_map_resolution");
  EXPECT_EQ(r.code, std::optional<int>(2)) << r.log;
  EXPECT_NE(r.log.find(yaml.string() + ": resolution: 0.05 m per cell, but mapping is configured for 0.025 m per cell"),
            std::string::npos)
      << r.log;
}

}  // namespace
}  // namespace tiago
