#pragma once
/// @file
/// What every program's main() shares: signal handling, logging set-up,
/// and the translation of failures into exit codes at the process boundary
/// (0 success, 1 failure, 2 bad usage or bad configuration).

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace tiago {

inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

/// Installs the SIGINT/SIGTERM handling, initialises logging for `program`
/// from the environment (TIAGO_LOG_LEVEL, TIAGO_LOG_FILE) and runs `body`.
/// A tiago::config::ConfigError or CLI11 parse error is logged and gives
/// exit code 2; any other exception is logged and gives 1.
int run_main(const std::string& program, const std::function<int()>& body);

/// Parses the command line; exits the process with 0 after --help and with
/// 2 (the message on stderr) after a usage error.
void parse_cli(CLI::App& app, int argc, char** argv);

}  // namespace tiago
