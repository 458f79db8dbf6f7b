#include "common/logging.hpp"

#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace tiago::log {

void init(const std::string& program, const Options& options) {
  auto level = spdlog::level::from_str(options.level);
  // from_str maps unknown names to "off": refuse them instead of going silent.
  if (level == spdlog::level::off && options.level != "off")
    throw std::invalid_argument("unknown log level '" + options.level +
                                "' (expected trace, debug, info, warn, error, critical or off)");
  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stderr_color_sink_mt>()};
  if (!options.file.empty())
    sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(options.file));
  auto logger = std::make_shared<spdlog::logger>(program, sinks.begin(), sinks.end());
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(level);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
}

Options options_from_env() {
  Options o;
  if (const char* l = std::getenv("TIAGO_LOG_LEVEL"); l && *l) o.level = l;
  if (const char* f = std::getenv("TIAGO_LOG_FILE"); f && *f) o.file = f;
  return o;
}

}  // namespace tiago::log
