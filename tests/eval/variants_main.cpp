// tiago_variants: a seeded kitchen variant, a world file derived from the
// stock kitchen at a level of difficulty (tests/eval/variants.hpp).
#include "common/config.hpp"
#include "common/main.hpp"
#include "common/robot/robot_description.hpp"
#include "tests/eval/variants.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_variants: writes a kitchen variant, a world file made from the stock kitchen by a seeded draw at\n"
      "a level of difficulty; the same level and seed give the same bytes. Level 1: the jars anywhere on the\n"
      "east worktop, any robot start with 0.2 m clearance, every chair nudged (0.10 m, 20 degrees). Level 2:\n"
      "also one or two chairs moved anywhere, up to two boxes on the table, sensor noise on. Level 3: also the\n"
      "jars on any worktop and a chair pushed across the floor during the run (`motions:`). Every world is\n"
      "checked (nothing in a fixture, the start free, every jar and the table within the arm's reach of the\n"
      "floor the robot can reach) and redrawn from the same seed until it passes."};
  int level = 1;
  std::uint64_t seed = 0;
  std::string out, base_file, robot_file;
  int max_attempts = 200;
  app.add_option("--level", level, "difficulty, 1 to 3")->required()->check(CLI::Range(1, 3));
  app.add_option("--seed", seed, "the draw's seed (a non-negative integer)")
      ->required()
      ->check(CLI::Validator(
          [](std::string& text) {
            // CLI11 saturates a number too large for 64 bits: refuse it instead.
            errno = 0;
            const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
            if (digits) (void)std::strtoull(text.c_str(), nullptr, 10);
            return digits && errno != ERANGE ? std::string()
                                             : "expected an integer in [0, 2^64), got '" + text + "'";
          },
          ""));
  app.add_option("--out", out, "world file to write (YAML)")->required();
  app.add_option("--base", base_file, "world the variant is made from (default deploy/worlds/kitchen.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--robot", robot_file, "robot description (default deploy/robots/tiago.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--max-attempts", max_attempts, "draws to try before giving up")->check(CLI::Range(1, 100000));
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_variants", [&] {
    const std::filesystem::path base = base_file.empty() ? tiago::sim::default_world_file() : std::filesystem::path(base_file);
    std::ifstream in(base);
    if (!in) throw tiago::config::ConfigError(base.string(), "", "cannot open the file");
    std::stringstream text;
    text << in.rdbuf();
    const auto robot = tiago::robot::load_robot(robot_file.empty() ? tiago::robot::default_robot_file()
                                                                    : std::filesystem::path(robot_file));
    const tiago::eval::VariantGenerator generator(text.str(), base.string(), robot);
    const auto variant = generator.generate(level, seed, max_attempts);
    // Written next to its place and renamed, so that a reader never sees half a file.
    const std::filesystem::path target(out);
    const std::filesystem::path partial = target.string() + ".partial";
    {
      std::ofstream file(partial, std::ios::binary);
      file << variant.yaml;
      if (!file.flush()) throw tiago::config::ConfigError(out, "--out", "cannot write the file (does its folder exist?)");
    }
    std::filesystem::rename(partial, target);
    fmt::print("tiago_variants: level {} seed {}: {} after {} attempt(s)\n", level, seed, out, variant.attempts);
    return 0;
  });
}
