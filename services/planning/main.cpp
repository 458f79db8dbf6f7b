// tiago_planning: A* (and OMPL's planners) over the configuration space.
#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"
#include "services/planning/planning_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_planning: answers plan requests (rt/plan/goal -> rt/plan/result) on the configuration space from\n"
      "rt/cspace with A* (default) or OMPL's rrtconnect, rrtstar, prmstar or bitstar, and publishes each path on\n"
      "rt/path. Domain from TIAGO_DOMAIN_ID, transport from TIAGO_DDS_PROFILE (default shm)."};
  std::string config_file;
  bool free_running = false;
  app.add_option("--config", config_file, "YAML file of planning settings (see deploy/config/planning.yaml)")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-lockstep", free_running, "do not take part in the simulator's lockstep");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_planning", [&] {
    auto cfg = tiago::planning::load_planning_config(config_file);
    if (free_running) cfg.lockstep = false;
    tiago::dds::Node node("tiago_planning");
    tiago::planning::PlanningNode planning(node, cfg);
    tiago::log::info("tiago_planning: serving rt/plan{}, A* cost weight {}", cfg.lockstep ? " in lockstep" : "",
                     cfg.cost_weight);
    while (!tiago::shutdown::wait_for(std::chrono::seconds(30)))
      tiago::log::info("tiago_planning: {} plans served", planning.plans_served());
    return 0;
  });
}
