#pragma once
/// @file
/// The one logging wrapper of the stack. Libraries log through spdlog's
/// default logger (`tiago::log::info(...)` etc. are spdlog's functions);
/// each program's main decides where output goes with tiago::log::init.

#include <spdlog/spdlog.h>

#include <string>

namespace tiago::log {

using spdlog::critical;
using spdlog::debug;
using spdlog::error;
using spdlog::info;
using spdlog::trace;
using spdlog::warn;

struct Options {
  std::string level{"info"};  ///< trace, debug, info, warn, error, critical, off
  std::string file;           ///< also append to this file when not empty
};

/// Sets the default logger: coloured stderr (plus a file when asked), each
/// line tagged with `program`.
/// @throws std::invalid_argument if the level is not one of Options::level's.
void init(const std::string& program, const Options& options = {});

/// Reads TIAGO_LOG_LEVEL (default "info") and TIAGO_LOG_FILE.
Options options_from_env();

}  // namespace tiago::log
