// tiago_manipulation: named arm poses, reach, grasp and place with force feedback.
#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"
#include "services/manipulation/manipulation_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_manipulation: serves rt/manipulate (named pose, reach, grasp, place, release) with the arm and the\n"
      "gripper, from rt/joint_states, rt/gripper/state, rt/odom, rt/gps, rt/compass; commands rt/cmd/joints and\n"
      "rt/cmd/gripper. Domain from TIAGO_DOMAIN_ID, transport from TIAGO_DDS_PROFILE (default shm)."};
  std::string config_file;
  bool free_running = false;
  app.add_option("--config", config_file, "YAML file of manipulation settings (see deploy/config/manipulation.yaml)")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-lockstep", free_running, "do not take part in the simulator's lockstep");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_manipulation", [&] {
    auto cfg = tiago::manipulation::load_manipulation_config(config_file);
    if (free_running) cfg.lockstep = false;
    tiago::dds::Node node("tiago_manipulation");
    tiago::manipulation::ManipulationNode manipulation(node, cfg);
    tiago::log::info("tiago_manipulation: serving rt/manipulate{}", cfg.lockstep ? " in lockstep" : "");
    while (!tiago::shutdown::wait_for(std::chrono::seconds(30))) {
    }
    tiago::log::info("tiago_manipulation: stopping after {} requests", manipulation.goals_served());
    return 0;
  });
}
