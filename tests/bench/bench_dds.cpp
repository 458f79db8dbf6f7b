// bench_dds: DDS round-trip latency between two processes, over shared
// memory and over UDP loopback, for 100-byte and 1 MB messages.
//
// The bench starts a copy of itself (--echo) that sends every sample on
// bench/ping straight back on bench/pong; one round trip is one sample out
// and back. Prints a table and FIGURE lines (DESIGN.md).
#include "common/dds/types.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"
#include "tests/support/process.hpp"

#include <fmt/format.h>

#include <signal.h>

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <vector>

using namespace std::chrono_literals;
using namespace tiago;
using namespace tiago::dds;
using tiago_msgs::msg::Blob;

namespace {

int echo() {
  Node node("bench_echo");
  auto pong = node.publisher<Blob>("bench/pong", Qos::reliable(1));
  auto ping = node.subscribe<Blob>("bench/ping", Qos::reliable(1), [&](const Blob& b) { pong->publish(b); });
  while (!shutdown::wait_for(100ms)) {}
  return 0;
}

struct Stats {
  double p50_us{0};
  double p99_us{0};
  int lost{0};
};

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

class Pinger {
 public:
  explicit Pinger(Node& node)
      : ping_(node.publisher<Blob>("bench/ping", Qos::reliable(1))),
        pong_(node.subscribe<Blob>("bench/pong", Qos::reliable(1), [this](const Blob& b) {
          {
            std::lock_guard lock(mutex_);
            last_ = b.seq();
          }
          cv_.notify_all();
        })) {}

  bool connect(std::chrono::milliseconds timeout) {
    return ping_->wait_for_subscribers(1, timeout) && pong_->wait_for_publishers(1, timeout);
  }

  Stats run(std::size_t bytes, int samples, int warmup) {
    Blob b;
    b.data().assign(bytes, 0x5a);
    std::vector<double> rtt;
    Stats s;
    for (int i = 0; i < warmup + samples; ++i) {
      b.seq(++seq_);
      const auto t0 = std::chrono::steady_clock::now();
      ping_->publish(b);
      std::unique_lock lock(mutex_);
      if (!cv_.wait_for(lock, 2s, [&] { return last_ == seq_; })) {
        ++s.lost;
        continue;
      }
      const auto t1 = std::chrono::steady_clock::now();
      if (i >= warmup) rtt.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    if (!rtt.empty()) {
      s.p50_us = percentile(rtt, 0.50);
      s.p99_us = percentile(rtt, 0.99);
    }
    return s;
  }

 private:
  std::unique_ptr<Publisher<Blob>> ping_;
  std::unique_ptr<Subscriber<Blob>> pong_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t last_{0};
  std::uint64_t seq_{0};
};

/// Shared memory with Fast DDS's default 512 KiB segment: the untuned
/// baseline the shm profile is measured against.
std::string write_default_shm_profile() {
  auto path = std::filesystem::temp_directory_path() / "bench_shm_default.xml";
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + path.string());
  std::fputs(R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"><profiles>
  <transport_descriptors><transport_descriptor>
    <transport_id>bench_shm_default</transport_id><type>SHM</type>
  </transport_descriptor></transport_descriptors>
  <participant profile_name="tiago_bench_shm_default"><rtps>
    <useBuiltinTransports>false</useBuiltinTransports>
    <userTransports><transport_id>bench_shm_default</transport_id></userTransports>
  </rtps></participant>
</profiles></dds>
)", f);
  std::fclose(f);
  return path.string();
}

int bench(const std::string& self, int small_n, int large_n) {
  struct Case {
    std::string label;
    std::size_t bytes;
    int samples;
  };
  const int domain = test::test_domain(60);
  std::printf("%-12s %-6s %8s %12s %12s %6s\n", "transport", "size", "samples", "rtt p50 us", "rtt p99 us", "lost");
  std::vector<std::string> figures;
  int failures = 0;
  const auto default_shm = write_default_shm_profile();
  for (const std::string& profile : {std::string("shm"), std::string("udp"), default_shm}) {
    const bool baseline = profile == default_shm;
    const std::string name = baseline ? "shm_default" : profile;
    // The baseline is slow for large samples and only there for comparison.
    const std::vector<Case> cases = baseline ? std::vector<Case>{{"1MB", 1 << 20, std::max(10, large_n / 6)}}
                                             : std::vector<Case>{{"100B", 100, small_n}, {"1MB", 1 << 20, large_n}};
    const auto log = (std::filesystem::temp_directory_path() / ("bench_dds_echo_" + name + ".log")).string();
    test::ChildProcess child({self, "--echo"},
                             {{"TIAGO_DDS_PROFILE", profile}, {"TIAGO_DOMAIN_ID", std::to_string(domain)},
                              {"TIAGO_LOG_LEVEL", "warn"}},
                             log);
    Node node("bench_ping", NodeOptions{profile, domain});
    Pinger pinger(node);
    if (!pinger.connect(10s)) {
      log::error("{}: the echo process did not match within 10 s (its log: {})", name, log);
      return 1;
    }
    for (const auto& c : cases) {
      auto s = pinger.run(c.bytes, c.samples, std::max(5, c.samples / 20));
      std::printf("%-12s %-6s %8d %12.1f %12.1f %6d\n", name.c_str(), c.label.c_str(), c.samples, s.p50_us,
                  s.p99_us, s.lost);
      std::fflush(stdout);
      figures.push_back(fmt::format("FIGURE {}_{}_rtt_p50_us {:.1f} us", name, c.label, s.p50_us));
      figures.push_back(fmt::format("FIGURE {}_{}_rtt_p99_us {:.1f} us", name, c.label, s.p99_us));
      failures += s.lost;
    }
    child.signal(SIGTERM);
    child.wait(5s);
  }
  for (const auto& f : figures) std::printf("%s\n", f.c_str());
  if (failures) log::error("{} round trips got no answer within 2 s", failures);
  return failures ? 1 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS round-trip latency between two processes over shared memory and UDP loopback."};
  bool echo_mode = false;
  int small_n = 2000, large_n = 300;
  app.add_flag("--echo", echo_mode, "act as the echo process (started by the bench itself)");
  app.add_option("--small-samples", small_n, "round trips of 100 bytes per transport")->check(CLI::Range(10, 1000000));
  app.add_option("--large-samples", large_n, "round trips of 1 MB per transport")->check(CLI::Range(10, 100000));
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main(echo_mode ? "bench_dds_echo" : "bench_dds", [&] {
    if (echo_mode) return echo();
    return bench(std::filesystem::canonical("/proc/self/exe").string(), small_n, large_n);
  });
}
