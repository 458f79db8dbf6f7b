// tiago_mapping: lidar + pose -> occupancy grid -> configuration space.
#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"
#include "services/mapping/mapping_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_mapping: builds an occupancy grid from rt/scan and the pose (rt/odom, rt/gps, rt/compass) and\n"
      "publishes it on rt/map, with the configuration space (obstacles grown by the robot's radius, then a cost gradient) on rt/cspace.\n"
      "Domain from TIAGO_DOMAIN_ID, transport from TIAGO_DDS_PROFILE (default shm)."};
  std::string config_file, load, save;
  bool free_running = false;
  app.add_option("--config", config_file, "YAML file of mapping settings (see deploy/config/mapping.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--load", load, "start from this map (map_server YAML)")->check(CLI::ExistingFile);
  app.add_option("--save", save, "write the map here (map_server YAML + PGM, and <stem>_cspace.*) on exit");
  app.add_flag("--no-lockstep", free_running, "do not take part in the simulator's lockstep");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_mapping", [&] {
    auto cfg = tiago::mapping::load_mapping_config(config_file);
    if (!load.empty()) cfg.load = load;
    if (!save.empty()) cfg.save = save;
    if (free_running) cfg.lockstep = false;
    tiago::dds::Node node("tiago_mapping");
    tiago::mapping::MappingNode mapping(node, cfg);
    tiago::log::info("tiago_mapping: {} m cells, publishing rt/map and rt/cspace every {} s of simulation time{}{}",
                     cfg.resolution, cfg.publish_period, cfg.lockstep ? ", in lockstep" : "",
                     cfg.save.empty() ? "" : ", saving to " + cfg.save);
    while (!tiago::shutdown::wait_for(std::chrono::seconds(30)))
      tiago::log::info("tiago_mapping: {} scans integrated", mapping.scans_integrated());
    tiago::log::info("tiago_mapping: stopping after {} scans", mapping.scans_integrated());
    return 0;
  });
}
