#pragma once
/// @file
/// Evaluation only (it writes ground truth): seeded kitchen variants, world
/// files derived from the stock kitchen at a level of difficulty, for
/// judging the mission over many worlds instead of the one it was tuned on
/// (DESIGN.md, "Judged over variants"). No DDS; never linked into a robot
/// service.
///
/// Levels, each including the one before:
///  - 1: the jars anywhere on the first worktop (the east counter), their
///    outline at least 0.06 m inside its edges, 0.15 m apart centre to
///    centre, any yaw, clear of the boxes there; the robot at any pose on
///    the open floor with 0.2 m clearance round its footprint, any heading,
///    in the floor's main connected part; every chair moved up to 0.10 m and
///    turned up to 20 degrees; sensor_noise false.
///  - 2: also one or two chairs moved anywhere on the open floor, zero to
///    two boxes (copies of the world's `boxes:` with new names) standing on
///    the placement surface (the kitchen table) with room left for three
///    jars; sensor_noise true.
///  - 3: also the jars on any worktop, and one `motions:` entry: a chair
///    pushed 1-2 m along a one- or two-segment path at 0.5-1.0 m/s from a
///    time in [10, 60] s, on free floor.
///
/// Every draw is checked before it is accepted: sim::parse_world() and
/// sim::validate_robot_start() accept it, the floor the robot's footprint
/// can cover joins the start to a stand-point for every jar and for three
/// places on the table (see ArmReach for the reach), and a failed draw is
/// redrawn from the same generator, so the file depends only on the base,
/// the robot, the level and the seed.

#include "common/robot/robot_description.hpp"
#include "simulator/world.hpp"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace tiago::eval {

/// The body's top above the floor, m, as the simulator's base collision
/// models it: the footprint circle is an obstacle for every fixture that
/// starts below this.
inline constexpr double kRobotBodyTop = 1.6;

/// How far the arm reaches, horizontally, from the centre of the base, as a
/// function of the height of the grasp point. The model: grasp_frame's
/// position from the forward kinematics of the robot description, sampled
/// uniformly (seeded) over the joint limits of the torso lift and the arm,
/// keeping only configurations whose approach axis (grasp_frame's x) is
/// within 20 degrees of horizontal, as for the side grasp of a jar; per
/// 2 cm band of height, the largest horizontal distance of the grasp point
/// from the base centre. Sampling gives a lower bound of the true reach;
/// self-collision and the arm meeting the furniture are not modelled, nor
/// the heading (the base turns in place, so only the distance matters).
class ArmReach {
 public:
  /// @throws std::out_of_range if the description has no grasp_frame.
  explicit ArmReach(const robot::RobotDescription& robot, int samples = 200000, std::uint64_t seed = 1);
  /// Reach at grasp height `z` (m above the floor), m; 0 where the
  /// grasp point never gets.
  double at(double z) const;
  /// The largest reach at any height, m.
  double max() const;

 private:
  static constexpr double kBand = 0.02;  ///< m
  std::vector<double> reach_;            ///< per band from z = 0
};

/// One generated world file.
struct Variant {
  std::string yaml;  ///< the file's bytes
  int attempts{0};   ///< draws made; the last one is the file
};

/// Makes kitchen variants from a base world.
class VariantGenerator {
 public:
  /// `base_yaml` is the base world's text (deploy/worlds/kitchen.yaml),
  /// `base_name` its file in messages (the header of the files written
  /// names its last component only, so that they do not depend on where
  /// the base lies).
  /// @throws tiago::config::ConfigError if the base is not a valid world,
  /// names no worktops or no placement surface.
  VariantGenerator(const std::string& base_yaml, const std::string& base_name, const robot::RobotDescription& robot);
  ~VariantGenerator();
  VariantGenerator(VariantGenerator&&) noexcept;
  VariantGenerator& operator=(VariantGenerator&&) noexcept;

  /// The world file for `level` (1..3) and `seed`: the same bytes for the
  /// same level, seed, base and robot.
  /// @throws std::invalid_argument for a level outside 1..3.
  /// @throws std::runtime_error if no draw in `max_attempts` is valid.
  Variant generate(int level, std::uint64_t seed, int max_attempts = 200) const;

  const sim::World& base() const;
  const ArmReach& reach() const;
  double footprint_radius() const;

 private:
  struct Impl;
  std::unique_ptr<const Impl> impl_;
};

}  // namespace tiago::eval
