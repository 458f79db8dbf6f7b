// tiago_sim: the simulated Tiago in its kitchen, over DDS.
#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "simulator/sim_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_sim: the simulated Tiago in its kitchen. Publishes clock, scan, gps, compass, odom, joint_states,\n"
      "gripper/state, head_camera/{rgb,depth,info} and sim/ground_truth; obeys cmd/wheels, cmd/joints and\n"
      "cmd/gripper. Domain from TIAGO_DOMAIN_ID, transport from TIAGO_DDS_PROFILE (default shm)."};
  std::string config_file, world, robot, mode;
  double rtf = 0, duration = -1;
  int wait_for = -1;
  bool no_camera = false, stop_on_leave = false;
  std::string snapshots;
  app.add_option("--config", config_file, "YAML file of simulator settings (see deploy/config/sim.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--world", world, "world file (default deploy/worlds/kitchen.yaml)")->check(CLI::ExistingFile);
  app.add_option("--robot", robot, "robot description (default deploy/robots/tiago.yaml)")->check(CLI::ExistingFile);
  app.add_option("--mode", mode, "lockstep (wait for every synchronous participant each step) or realtime")
      ->check(CLI::IsMember({"lockstep", "realtime"}));
  app.add_option("--rtf", rtf, "realtime mode: simulated seconds per wall second")->check(CLI::Range(0.01, 1000.0));
  app.add_option("--duration", duration, "stop after this many simulated seconds (0: run until Ctrl-C)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--wait-for", wait_for, "lockstep: synchronous participants to wait for before time starts")
      ->check(CLI::Range(0, 64));
  app.add_flag("--no-camera", no_camera, "do not render the head camera");
  std::string noise;
  app.add_option("--sensor-noise", noise, "world | on | off: seeded sensor noise (default: as sim.yaml, world)")
      ->check(CLI::IsMember({"world", "on", "off"}));
  app.add_flag("--stop-on-leave", stop_on_leave,
               "lockstep: stop when a synchronous participant leaves (a run's driver that is done)");
  app.add_option("--snapshots", snapshots,
                 "write top_down_{start,end}.png and head_camera_{start,end}.png into this folder");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_sim", [&] {
    auto cfg = tiago::sim::load_sim_config(config_file);
    if (!world.empty()) cfg.world = world;
    if (!robot.empty()) cfg.robot = robot;
    if (!mode.empty()) cfg.mode = mode;
    if (rtf > 0) cfg.real_time_factor = rtf;
    if (duration >= 0) cfg.duration = duration;
    if (wait_for >= 0) cfg.wait_for = wait_for;
    if (no_camera) cfg.camera = false;
    if (!noise.empty()) cfg.sensor_noise = noise;
    if (stop_on_leave) cfg.stop_on_leave = true;
    if (!snapshots.empty()) cfg.snapshot_dir = snapshots;
    tiago::dds::Node node("tiago_sim");
    tiago::sim::SimNode sim(node, cfg);
    const auto& w = sim.simulation().world();
    tiago::log::info("tiago_sim: world '{}' ({} fixtures, {} jars, {} boxes) from {}", w.name, w.fixtures.size(),
                     w.jars.size(), w.boxes.size(), w.file);
    tiago::log::info("tiago_sim: {} mode, {} s steps, domain {}, profile {}; publishing on rt/clock, rt/scan, "
                     "rt/gps, rt/compass, rt/odom, rt/joint_states, rt/gripper/state, rt/head_camera/*, rt/sim/ground_truth, "
                     "rt/sim/contacts",
                     cfg.mode, cfg.control_period, node.domain(), node.profile());
    sim.run();
    const auto& s = sim.stats();
    tiago::log::info("tiago_sim: stopped at t = {:.2f} s after {} steps (physics {:.3f} s, lidar {:.3f} s, camera "
                     "{:.3f} s, publishing {:.3f} s, commands {:.3f} s, waiting {:.3f} s of wall time; {} commands "
                     "rejected)",
                     sim.simulation().time(), s.steps, s.physics_s, s.lidar_s, s.camera_s, s.publish_s, s.commands_s,
                     s.wait_s, s.rejected_commands);
    const auto& base = sim.simulation().base_pose();
    tiago::log::info("tiago_sim: the base ends at ({:.3f}, {:.3f}, {:.3f}) after {} collision(s) with the furniture",
                     base.x, base.y, base.yaw, sim.simulation().collisions());
    return 0;
  });
}
