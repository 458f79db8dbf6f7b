#pragma once
/// @file
/// What tiago_bt keeps of a mission across a restart of its process
/// (compose starts a tree that died again): the targets carried and given
/// up, the spots jars were placed on, and the jar in the hand. tiago_bt
/// writes it whenever it changes and reads it back when it starts on a
/// checkpoint file that exists. Plain data and a JSON file: no DDS.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace tiago::bt {

struct Checkpoint {
  /// A jar in the hand, or one a grasp was under way for.
  struct Jar {
    std::string label;
    std::vector<double> base;                   ///< x;y;z where its base stood, world frame
    std::optional<std::array<double, 3>> robot;  ///< x, y, yaw where the robot stood for the grasp
    bool operator==(const Jar&) const = default;
  };
  std::vector<std::string> carried;
  std::vector<std::string> given_up;
  std::vector<std::array<double, 2>> placed;  ///< x, y of each spot a jar was placed on
  std::optional<Jar> held;
  /// The jar of a grasp that was under way when the checkpoint was written:
  /// whether it ended in the hand, the fingers' forces tell.
  std::optional<Jar> grasping;
  bool operator==(const Checkpoint&) const = default;
};

/// "carried honey; 1 spot used; jam_purple in the hand", for the log.
std::string describe(const Checkpoint& c);

std::string to_json(const Checkpoint& c);
/// Throws std::runtime_error naming what is wrong with `text`.
Checkpoint checkpoint_from_json(const std::string& text);

/// Writes `c` to `file` so that a reader never sees half of it (a
/// temporary file, renamed). Throws std::runtime_error if it cannot.
void save_checkpoint(const std::filesystem::path& file, const Checkpoint& c);
/// The checkpoint in `file`, or none if there is no such file; throws
/// config::ConfigError (naming the file) if it cannot be read or parsed.
std::optional<Checkpoint> load_checkpoint(const std::filesystem::path& file);

}  // namespace tiago::bt
