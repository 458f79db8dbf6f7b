#include "common/main.hpp"

#include "common/config.hpp"
#include "common/logging.hpp"
#include "common/shutdown.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>

namespace tiago {

int run_main(const std::string& program, const std::function<int()>& body) {
  shutdown::install();
  try {
    log::init(program, log::options_from_env());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s (from TIAGO_LOG_LEVEL / TIAGO_LOG_FILE)\n", program.c_str(), e.what());
    return kExitUsage;
  }
  try {
    return body();
  } catch (const config::ConfigError& e) {
    log::error("bad configuration: {}", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    log::critical("{}", e.what());
    return kExitFailure;
  }
}

void parse_cli(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::exit(app.exit(e));
  } catch (const CLI::CallForAllHelp& e) {
    std::exit(app.exit(e));
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    std::exit(kExitUsage);
  }
}

}  // namespace tiago
