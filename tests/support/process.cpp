#include "tests/support/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace tiago::test {

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
                           const std::string& log_file) {
  std::map<std::string, std::string> merged;
  for (char** e = environ; *e; ++e) {
    std::string kv(*e);
    auto eq = kv.find('=');
    if (eq != std::string::npos) merged[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : env) merged[k] = v;
  std::vector<std::string> env_strings;
  for (const auto& [k, v] : merged) env_strings.push_back(k + "=" + v);
  std::vector<char*> envp, args;
  for (auto& s : env_strings) envp.push_back(s.data());
  envp.push_back(nullptr);
  std::vector<std::string> argv_copy = argv;
  for (auto& a : argv_copy) args.push_back(a.data());
  args.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!log_file.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  // The child must not inherit a blocked SIGTERM/SIGINT from a parent that
  // installed tiago::shutdown.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  int rc = posix_spawn(&pid_, args[0], &actions, &attr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
}

ChildProcess::~ChildProcess() {
  if (running()) {
    ::kill(pid_, SIGKILL);
    wait(std::chrono::seconds(5));
  }
}

void ChildProcess::signal(int sig) const { ::kill(pid_, sig); }

std::optional<int> ChildProcess::wait(std::chrono::milliseconds timeout) {
  if (status_) return status_;
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int st = 0;
    pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      return status_;
    }
    if (std::chrono::steady_clock::now() >= end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool ChildProcess::running() { return !wait(std::chrono::milliseconds(0)).has_value(); }

namespace {

std::set<std::string> socket_inodes(pid_t pid) {
  std::set<std::string> inodes;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code ec2;
    auto target = std::filesystem::read_symlink(e.path(), ec2).string();
    if (target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  return inodes;
}

}  // namespace

int udp_socket_count(pid_t pid) {
  const auto inodes = socket_inodes(pid);
  int n = 0;
  for (const char* table : {"/net/udp", "/net/udp6"}) {
    std::ifstream f("/proc/" + std::to_string(pid) + table);
    std::string line;
    std::getline(f, line);  // header
    while (std::getline(f, line)) {
      std::istringstream in(line);
      std::string field;
      // sl local rem st tx:rx tr:tm retr uid timeout inode
      for (int i = 0; i < 10 && in >> field; ++i) {}
      if (inodes.count(field)) ++n;
    }
  }
  return n;
}

std::vector<pid_t> descendants(pid_t pid, const std::string& prefix) {
  // Parent and command name of every process: /proc/<pid>/stat is
  // "pid (comm) state ppid ...", and comm may hold spaces and parentheses.
  std::map<pid_t, std::vector<std::pair<pid_t, std::string>>> children;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const auto name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream f(e.path() / "stat");
    std::string stat;
    if (!std::getline(f, stat)) continue;
    const auto open = stat.find('('), close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    char state;
    pid_t ppid;
    if (rest >> state >> ppid)
      children[ppid].emplace_back(std::stoi(name), stat.substr(open + 1, close - open - 1));
  }
  std::vector<pid_t> found, todo{pid};
  while (!todo.empty()) {
    const pid_t p = todo.back();
    todo.pop_back();
    for (const auto& [child, comm] : children[p]) {
      todo.push_back(child);
      if (comm.rfind(prefix, 0) == 0) found.push_back(child);
    }
  }
  return found;
}

std::set<std::string> shm_files_mapped(pid_t pid) {
  std::set<std::string> files;
  std::ifstream f("/proc/" + std::to_string(pid) + "/maps");
  std::string line;
  while (std::getline(f, line)) {
    auto pos = line.find("/dev/shm/");
    if (pos == std::string::npos) continue;
    auto name = line.substr(pos);
    if (auto del = name.find(" (deleted)"); del != std::string::npos) name = name.substr(0, del);
    files.insert(name);
  }
  return files;
}

std::set<std::string> shm_files() {
  std::set<std::string> files;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) files.insert(e.path().string());
  return files;
}

std::set<std::string> shm_files_made_by(pid_t pid, const std::set<std::string>& before) {
  std::set<std::string> made;
  for (const auto& f : shm_files_mapped(pid))
    if (!before.count(f)) made.insert(f);
  return made;
}

void remove_shm_left_by_killed(int domain, const std::set<std::string>& made) {
  for (const auto& f : made) {
    std::filesystem::remove(f);
    std::filesystem::remove(f + "_el");
  }
  // Shared-memory ports of a domain are 7400 + 250 * domain + 0..249 (the
  // RTPS port mapping that Fast DDS reuses for its SHM ports).
  const int base = 7400 + 250 * domain;
  for (const auto& f : shm_files()) {
    const auto name = std::filesystem::path(f).filename().string();
    for (const std::string prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
      if (name.rfind(prefix, 0) != 0) continue;
      const int port = std::atoi(name.c_str() + prefix.size());
      if (port >= base && port < base + 250) std::filesystem::remove(f);
    }
  }
}

std::map<std::string, std::string> dds_env(int domain, const std::string& log_level) {
  return {{"TIAGO_DOMAIN_ID", std::to_string(domain)}, {"TIAGO_DDS_PROFILE", "shm"}, {"TIAGO_LOG_LEVEL", log_level}};
}

std::string temp_log(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("tiago_" + name + "_" + std::to_string(::getpid()) + ".log"))
      .string();
}

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  return {std::istreambuf_iterator<char>(f), {}};
}

int test_domain(int offset) {
  const char* base = std::getenv("TIAGO_TEST_DOMAIN_BASE");
  return (base && *base ? std::atoi(base) : 100) + offset;
}

}  // namespace tiago::test
