// bench_simulator: the real-time factor of tiago_sim in lockstep with one
// synchronous client (this program), with all sensors on (lidar 10 Hz,
// camera 5 Hz, state at 100 Hz), and where the simulator's time goes.
// Prints a table and FIGURE lines (DESIGN.md).
#include "common/logging.hpp"
#include "common/main.hpp"
#include "tests/support/lockstep_client.hpp"
#include "tests/support/process.hpp"

#include <signal.h>

#include <cstdio>
#include <regex>

using namespace tiago;

int main(int argc, char** argv) {
  CLI::App app{"Real-time factor of tiago_sim in lockstep with one synchronous client, and its cost split."};
  double duration = 20.0;
  bool camera = true;
  app.add_option("--duration", duration, "simulated seconds to run")->check(CLI::Range(1.0, 600.0));
  app.add_flag("!--no-camera", camera, "leave the head camera off");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("bench_simulator", [&] {
    const int domain = test::test_domain(70);
    const auto log = test::temp_log("bench_simulator");
    std::vector<std::string> args{TIAGO_SIM, "--wait-for", "1", "--duration", std::to_string(duration)};
    if (!camera) args.push_back("--no-camera");
    test::ChildProcess sim(args, test::dds_env(domain, "info"), log);
    test::LockstepClient client(domain, "bench_client");
    // Drive a slow circle so that every sensor reading changes, commanded
    // every tick as navigation does (a command expires after 0.25 s).
    bool started = false;
    auto t0 = std::chrono::steady_clock::now();
    const bool ok = client.run(duration, [&](double) {
      if (!started) {
        started = true;
        t0 = std::chrono::steady_clock::now();
      }
      client.wheels(2.0, 3.0);
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    client.leave();
    if (!ok) {
      log::error("the simulator's clock stalled; its log: {}", log);
      return 1;
    }
    if (!sim.wait(std::chrono::seconds(20))) {
      log::error("tiago_sim did not stop after its duration; its log: {}", log);
      return 1;
    }
    // The simulator's own account of its wall time, from its last line.
    const std::string text = test::read_file(log);
    std::smatch m;
    const std::regex re(R"(physics ([0-9.]+) s, lidar ([0-9.]+) s, camera ([0-9.]+) s, publishing ([0-9.]+) s, commands ([0-9.]+) s, waiting ([0-9.]+) s)");
    if (!std::regex_search(text, m, re)) {
      log::error("no cost split in the simulator's log {}", log);
      return 1;
    }
    const double physics = std::stod(m[1]), lidar = std::stod(m[2]), cam = std::stod(m[3]), pub = std::stod(m[4]),
                 commands = std::stod(m[5]), waiting = std::stod(m[6]);
    const double rtf = duration / wall;
    std::printf("simulated %.1f s in %.2f s of wall time: %.1fx real time (camera %s)\n", duration, wall, rtf,
                camera ? "on" : "off");
    std::printf("%-28s %10s %8s\n", "part (wall time)", "s", "share");
    for (auto [name, v] : std::vector<std::pair<const char*, double>>{{"physics", physics},
                                                                      {"lidar ray casting", lidar},
                                                                      {"camera ray casting", cam},
                                                                      {"DDS publishing", pub},
                                                                      {"DDS taking commands", commands},
                                                                      {"waiting for the client", waiting},
                                                                      {"the rest", wall - physics - lidar - cam - pub - commands - waiting}})
      std::printf("%-28s %10.3f %7.1f%%\n", name, v, 100.0 * v / wall);
    std::printf("FIGURE sim_rtf %.2f x\n", rtf);
    std::printf("FIGURE sim_physics_ms_per_s %.2f ms\n", 1000 * physics / duration);
    std::printf("FIGURE sim_lidar_ms_per_s %.2f ms\n", 1000 * lidar / duration);
    std::printf("FIGURE sim_camera_ms_per_s %.2f ms\n", 1000 * cam / duration);
    std::printf("FIGURE sim_dds_ms_per_s %.2f ms\n", 1000 * (pub + commands) / duration);
    std::printf("FIGURE sim_lockstep_wait_ms_per_s %.2f ms\n", 1000 * waiting / duration);
    return 0;
  });
}
