// deploy/compose.sh up and down: every service started, running, and all
// of them stopped again.
#include "common/dds/node.hpp"
#include "common/dds/types.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#ifndef TIAGO_SOURCE_DIR
#error "TIAGO_SOURCE_DIR and TIAGO_BUILD_DIR must be defined"
#endif

namespace tiago {
namespace {

using namespace std::chrono_literals;

TEST(Compose, UpStartsEveryServiceAndDownStopsThemAll) {
  const int domain = test::test_domain(55);
  const auto run = std::filesystem::temp_directory_path() / ("compose_up_" + std::to_string(::getpid()));
  std::filesystem::remove_all(run);
  auto env = test::dds_env(domain, "info");
  env["TIAGO_BUILD_DIR"] = TIAGO_BUILD_DIR;
  const std::string compose = TIAGO_SOURCE_DIR "/deploy/compose.sh";
  const auto log = test::temp_log("compose_up");
  auto down = [&] {
    test::ChildProcess p({"/bin/bash", compose, "down", "--run", run.string()}, env, log + ".down");
    return p.wait(60s);
  };
  // Whatever happens below, nothing is left running.
  struct Guard {
    std::function<void()> f;
    ~Guard() { f(); }
  } guard{[&] {
    if (std::filesystem::exists(run / "pids")) down();
  }};
  test::ChildProcess up({"/bin/bash", compose, "up", "--run", run.string()}, env, log);
  ASSERT_EQ(up.wait(30s), std::optional<int>(0)) << test::read_file(log);
  std::vector<std::pair<std::string, pid_t>> pids;
  {
    std::ifstream f(run / "pids");
    std::string name;
    pid_t pid;
    while (f >> name >> pid) pids.emplace_back(name, pid);
  }
  ASSERT_EQ(pids.size(), 6u) << test::read_file(log);
  for (const auto& [name, pid] : pids) EXPECT_EQ(::kill(pid, 0), 0) << name << " is not running";
  // They are on the domain: the detections of the camera arrive.
  dds::Node node("compose_test", dds::NodeOptions{"shm", domain});
  auto detections = node.latest<tiago_msgs::msg::Detections>("detections", dds::Qos::latched());
  EXPECT_TRUE(test::eventually([&] { return detections->get().has_value(); }, 20s))
      << test::read_file((run / "perception.log").string());

  ASSERT_EQ(down(), std::optional<int>(0)) << test::read_file(log + ".down");
  for (const auto& [name, pid] : pids)
    EXPECT_TRUE(test::eventually([&, pid = pid] { return ::kill(pid, 0) != 0; }, 5s)) << name << " still runs";
  const auto text = test::read_file(log + ".down");
  EXPECT_EQ(text.find("killed"), std::string::npos) << "a service had to be killed:\n" << text;
  EXPECT_TRUE(std::filesystem::exists(run / "map.yaml")) << "mapping saved its map on the way out";
  std::filesystem::remove_all(run);
}

}  // namespace
}  // namespace tiago
