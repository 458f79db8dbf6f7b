// tiago_navigation: follows paths with the proportional controller.
#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"
#include "services/navigation/navigation_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_navigation: serves navigate requests (rt/navigate/goal -> rt/navigate/result): follow a path, or\n"
      "plan one to a goal through rt/plan; drive straight; turn in place; stop. Drives rt/cmd/wheels from rt/gps,\n"
      "rt/compass and rt/odom, and stops for what rt/scan shows in the way. Domain from TIAGO_DOMAIN_ID, transport\n"
      "from TIAGO_DDS_PROFILE (default shm)."};
  std::string config_file;
  bool free_running = false;
  app.add_option("--config", config_file, "YAML file of navigation settings (see deploy/config/navigation.yaml)")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-lockstep", free_running, "do not take part in the simulator's lockstep");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_navigation", [&] {
    auto cfg = tiago::navigation::load_navigation_config(config_file);
    if (free_running) cfg.lockstep = false;
    tiago::dds::Node node("tiago_navigation");
    tiago::navigation::NavigationNode navigation(node, cfg);
    tiago::log::info("tiago_navigation: serving rt/navigate{}", cfg.lockstep ? " in lockstep" : "");
    while (!tiago::shutdown::wait_for(std::chrono::seconds(30)))
      tiago::log::info("tiago_navigation: {} goals served", navigation.goals_served());
    return 0;
  });
}
