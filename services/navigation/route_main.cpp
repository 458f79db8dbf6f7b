// tiago_route: drives a route file through the navigation service.
#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "services/navigation/route.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_route: drives the steps of a route file (goals to plan to and reach, turns in place) one after the\n"
      "other through rt/navigate, and exits 0 when all are done, 1 when one fails after its retries. The\n"
      "mapping phase's exploration route is deploy/config/exploration.yaml."};
  std::string file;
  bool free_running = false;
  app.add_option("route", file, "route YAML")->required()->check(CLI::ExistingFile);
  app.add_flag("--no-lockstep", free_running, "do not take part in the simulator's lockstep");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_route", [&] {
    const auto route = tiago::navigation::load_route(file);
    tiago::dds::Node node("tiago_route");
    tiago::navigation::RouteRunner runner(node, route, !free_running);
    tiago::log::info("tiago_route: {} steps from {}", route.steps.size(), file);
    if (!runner.wait()) {
      tiago::log::error("tiago_route: {}", runner.failure());
      return tiago::kExitFailure;
    }
    tiago::log::info("tiago_route: all {} steps done", route.steps.size());
    return 0;
  });
}
