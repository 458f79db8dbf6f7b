#pragma once
/// @file
/// Child processes for tests and benchmarks that cross process boundaries:
/// spawn with extra environment, signal, wait with a deadline, and the
/// inspection of what a process holds (UDP sockets, shared-memory files).

#include <sys/types.h>

#include <chrono>
#include <map>
#include <thread>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace tiago::test {

class ChildProcess {
 public:
  /// Starts `argv[0]` with `argv`, the current environment plus `env`, and
  /// its stdout/stderr going to `log_file` (inherited when empty).
  /// @throws std::runtime_error if it cannot be started.
  ChildProcess(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
               const std::string& log_file = "");
  /// Kills (SIGKILL) and reaps a child still running.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  void signal(int sig) const;
  /// Waits up to `timeout` for the child to end; its exit code, or
  /// 128 + signal number if a signal ended it; nullopt if still running.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  bool running();

 private:
  pid_t pid_{-1};
  std::optional<int> status_;
};

/// The processes below `pid` (children, their children, ...) whose command
/// name starts with `prefix`, as /proc shows them now.
std::vector<pid_t> descendants(pid_t pid, const std::string& prefix = "");

/// Number of UDP (v4 and v6) sockets the process `pid` has open.
int udp_socket_count(pid_t pid);

/// The /dev/shm files that process `pid` has mapped.
std::set<std::string> shm_files_mapped(pid_t pid);

/// Every file in /dev/shm.
std::set<std::string> shm_files();

/// The shared-memory files a child made: mapped by it and absent from
/// `before` (a shm_files() taken before it started).
std::set<std::string> shm_files_made_by(pid_t pid, const std::set<std::string>& before);

/// Removes what a process killed with SIGKILL left in /dev/shm for DDS
/// `domain`: the files in `made` (from shm_files_made_by) with their lock
/// files, and the domain's port files. Call when no participant of the
/// domain runs any more.
void remove_shm_left_by_killed(int domain, const std::set<std::string>& made);

/// The environment of a child on DDS `domain` over shared memory.
std::map<std::string, std::string> dds_env(int domain, const std::string& log_level = "warn");

/// A log file path in the temporary directory, unique to this process.
std::string temp_log(const std::string& name);

/// A whole file as text ("" if it cannot be read).
std::string read_file(const std::string& path);

/// A DDS domain for one test: TIAGO_TEST_DOMAIN_BASE (default 100) + offset,
/// so that tests, and test runs of several checkouts, never see each other.
int test_domain(int offset);

/// Polls `pred` every few milliseconds until it holds or `limit` of wall
/// time passed; returns its last value.
template <class Pred> bool eventually(Pred pred, std::chrono::milliseconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

}  // namespace tiago::test
