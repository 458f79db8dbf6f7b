// deploy/compose.sh up and down: every service started, running, and all
// of them stopped again; Ctrl-C during a mission stops everything.
#include "common/dds/node.hpp"
#include "common/dds/types.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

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

// Ctrl-C in a terminal sends SIGINT to the foreground process group: here
// compose.sh leads a group of its own, as a command typed in a shell does.
TEST(Compose, CtrlCDuringAMissionStopsEveryProcessAndLeavesNoSharedMemory) {
  const int domain = test::test_domain(56);
  const auto run = std::filesystem::temp_directory_path() / ("compose_ctrl_c_" + std::to_string(::getpid()));
  std::filesystem::remove_all(run);
  auto env = test::dds_env(domain, "info");
  env["TIAGO_BUILD_DIR"] = TIAGO_BUILD_DIR;
  const auto log = test::temp_log("compose_ctrl_c");
  const auto before = test::shm_files();
  test::ChildProcess compose({"/usr/bin/setsid", "/bin/bash", TIAGO_SOURCE_DIR "/deploy/compose.sh", "mission",
                              TIAGO_SOURCE_DIR "/services/bt/trees/three_jars.xml", "--out", run.string()},
                             env, log);
  // The tree runs once every service is up and in lockstep.
  const auto driver_log = (run / "driver.log").string();
  ASSERT_TRUE(test::eventually([&] { return test::read_file(driver_log).find("of the map is known") != std::string::npos; },
                               60s))
      << test::read_file(log) << test::read_file(driver_log);
  const auto processes = test::descendants(compose.pid(), "tiago_");
  ASSERT_EQ(processes.size(), 8u) << "six services, the tree and the judge\n" << test::read_file(log);
  std::set<std::string> made;
  for (pid_t p : processes) made.merge(test::shm_files_made_by(p, before));
  ASSERT_FALSE(made.empty()) << "the services talk over shared memory";

  ::kill(-compose.pid(), SIGINT);
  EXPECT_EQ(compose.wait(60s), std::optional<int>(130)) << test::read_file(log);
  for (pid_t p : processes)
    EXPECT_TRUE(test::eventually([p] { return ::kill(p, 0) != 0; }, 5s)) << "process " << p << " still runs";
  const auto text = test::read_file(log);
  EXPECT_EQ(text.find("killed"), std::string::npos) << "a process had to be killed:\n" << text;
  EXPECT_EQ(text.find("while stopping"), std::string::npos) << "a service did not stop cleanly:\n" << text;
  for (const auto& f : made) EXPECT_FALSE(std::filesystem::exists(f)) << f << " was left behind";
  if (!HasFailure()) std::filesystem::remove_all(run);
}

// deploy/config holds each service's settings: compose starts every service
// with its file from there, or from $TIAGO_CONFIG_DIR, so that an edit of
// one is what the run uses.
TEST(Compose, EachServiceIsStartedWithItsFileFromTheConfigFolder) {
  const int domain = test::test_domain(64);
  const auto run = std::filesystem::temp_directory_path() / ("compose_config_" + std::to_string(::getpid()));
  const auto configs = run.string() + "_configs";
  std::filesystem::remove_all(run);
  std::filesystem::create_directories(configs);
  std::ofstream(configs + "/planning.yaml") << "cost_weight: 2.0\nbogus_key: 1\n";
  auto env = test::dds_env(domain, "info");
  env["TIAGO_BUILD_DIR"] = TIAGO_BUILD_DIR;
  env["TIAGO_CONFIG_DIR"] = configs;
  const auto log = test::temp_log("compose_config");
  test::ChildProcess compose({"/bin/bash", TIAGO_SOURCE_DIR "/deploy/compose.sh", "--services", "sim planning",
                              "--run", run.string(), "--", "/bin/sleep", "60"},
                             env, log);
  EXPECT_EQ(compose.wait(60s), std::optional<int>(1)) << test::read_file(log);
  const auto planning = test::read_file((run / "planning.log").string());
  EXPECT_NE(planning.find(configs + "/planning.yaml: bogus_key: unknown key"), std::string::npos) << planning;
  const auto ended = test::read_file((run / "compose.json").string());
  EXPECT_NE(ended.find("\"crash\""), std::string::npos) << ended;
  EXPECT_NE(ended.find("\"planning\""), std::string::npos) << ended;
  if (!HasFailure()) {
    std::filesystem::remove_all(run);
    std::filesystem::remove_all(configs);
  }
}

// A robot service that dies is started again, after a back-off that
// doubles, with its log going on; past --restarts the run stops, and
// compose.json counts the restarts.
TEST(Compose, AServiceThatDiesIsRestartedUpToItsLimit) {
  const int domain = test::test_domain(66);
  const auto run = std::filesystem::temp_directory_path() / ("compose_restart_" + std::to_string(::getpid()));
  std::filesystem::remove_all(run);
  auto env = test::dds_env(domain, "info");
  env["TIAGO_BUILD_DIR"] = TIAGO_BUILD_DIR;
  const auto log = test::temp_log("compose_restart");
  const auto before = test::shm_files();
  test::ChildProcess compose({"/bin/bash", TIAGO_SOURCE_DIR "/deploy/compose.sh", "--services", "sim planning",
                              "--restarts", "2", "--run", run.string(), "--", "/bin/sleep", "60"},
                             env, log);
  std::set<std::string> made;
  std::vector<pid_t> killed;
  for (int k = 0; k < 3; ++k) {
    std::vector<pid_t> planning;
    ASSERT_TRUE(test::eventually(
        [&] {
          planning = test::descendants(compose.pid(), "tiago_planning");
          return planning.size() == 1 &&
                 std::find(killed.begin(), killed.end(), planning[0]) == killed.end() &&
                 test::read_file((run / "planning.log").string()).find("tiago_planning: serving") != std::string::npos;
        },
        20s))
        << "planning is not running (again): " << k << "\n" << test::read_file(log);
    made.merge(test::shm_files_made_by(planning[0], before));
    ::kill(planning[0], SIGKILL);
    killed.push_back(planning[0]);
  }
  EXPECT_EQ(compose.wait(30s), std::optional<int>(1)) << test::read_file(log);
  const auto text = test::read_file(log);
  EXPECT_NE(text.find("compose: planning was ended by signal 9; restarting it in 0.5 s (restart 1 of 2)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("restarting it in 1 s (restart 2 of 2)"), std::string::npos) << text;
  EXPECT_NE(text.find("compose: planning exited early with code 137"), std::string::npos) << text;
  const auto planning_log = test::read_file((run / "planning.log").string());
  EXPECT_NE(planning_log.find("---- compose: restart 2 of planning ----"), std::string::npos) << planning_log;
  const auto ended = test::read_file((run / "compose.json").string());
  EXPECT_NE(ended.find("\"reason\": \"crash\""), std::string::npos) << ended;
  EXPECT_NE(ended.find("\"restarts\": {\"planning\": 2}"), std::string::npos) << ended;
  test::remove_shm_left_by_killed(domain, made);
  if (!HasFailure()) std::filesystem::remove_all(run);
}

}  // namespace
}  // namespace tiago
