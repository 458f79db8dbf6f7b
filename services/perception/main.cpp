// tiago_perception: head camera -> jar and box positions in the world.
#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"
#include "services/perception/perception_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_perception: finds the jars and cereal boxes in rt/head_camera/{rgb,depth,info} by colour, places them\n"
      "in the world with the pose (rt/odom, rt/gps, rt/compass) and rt/joint_states, fuses repeated sightings\n"
      "into tracks and publishes them on rt/detections, and the height of what the depth image saw, cm a cell, on rt/height_map.\n"
      "Domain from TIAGO_DOMAIN_ID, transport from TIAGO_DDS_PROFILE (default shm)."};
  std::string config_file = tiago::perception::default_perception_file().string();
  bool free_running = false;
  app.add_option("--config", config_file, "YAML file of perception settings")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  std::string snapshots;
  app.add_flag("--no-lockstep", free_running, "do not take part in the simulator's lockstep");
  app.add_option("--snapshots", snapshots, "write a picture of the camera frame into this folder at each new detection");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_perception", [&] {
    auto cfg = tiago::perception::load_perception_config(config_file);
    if (free_running) cfg.lockstep = false;
    if (!snapshots.empty()) cfg.snapshot_dir = snapshots;
    tiago::dds::Node node("tiago_perception");
    tiago::perception::PerceptionNode perception(node, cfg);
    tiago::log::info("tiago_perception: looking for {} classes, publishing rt/detections and rt/height_map{}",
                     cfg.classes.size(), cfg.lockstep ? ", in lockstep" : "");
    while (!tiago::shutdown::wait_for(std::chrono::seconds(30)))
      tiago::log::info("tiago_perception: {} frames looked at", perception.frames());
    tiago::log::info("tiago_perception: stopping after {} frames", perception.frames());
    return 0;
  });
}
