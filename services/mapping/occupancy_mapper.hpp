#pragma once
/// @file
/// Occupancy grid mapping from a planar lidar and a known pose (the robot's
/// GPS and compass), with log-odds updates along each beam: the cells a
/// beam crosses become more likely free, the cell it ends in more likely
/// occupied, and nothing is learnt beyond its end (Thrun, Burgard, Fox,
/// "Probabilistic Robotics", 2005, ch. 9: the inverse sensor model with
/// log-odds). Knows nothing of DDS.

#include "common/grid/grid.hpp"

#include <cstdint>
#include <vector>

namespace tiago::mapping {

/// A lidar sweep in the lidar's frame (beam i points at angle_min + i * angle_increment).
struct Scan {
  double angle_min{0};        ///< rad
  double angle_increment{0};  ///< rad
  double range_min{0};        ///< m: shorter readings are discarded
  double range_max{0};        ///< m: readings at or beyond it saw nothing
  std::vector<float> ranges;  ///< m; inf or NaN: nothing in range
};

/// Where the lidar is in the world when it took the scan.
struct Pose2 {
  double x{0}, y{0}, yaw{0};  ///< m, m, rad (world frame)
};

struct MapperConfig {
  double resolution{0.025};     ///< m per cell
  Eigen::Vector2d min{-1, -1};  ///< m, world rectangle the grid covers at first
  Eigen::Vector2d max{1, 1};    ///< m
  bool grow{true};              ///< extend the grid when a beam ends outside it
  double max_extent{100.0};     ///< m: the grid never grows beyond this on a side (beams past it are dropped)
  double log_odds_hit{0.85};    ///< added to the cell a beam ends in (p = 0.7)
  double log_odds_miss{-0.4};   ///< added to each cell a beam crosses (p = 0.4)
  double log_odds_min{-4.0};    ///< clamps, so that a changed world can be relearnt
  double log_odds_max{4.0};
  double occupied_above{0.65};  ///< probability from which a cell reads occupied
  double free_below{0.25};      ///< probability under which a cell reads free
  /// The robot's own body, as a circle in the lidar's frame: readings that
  /// end inside it are the robot seeing itself and are dropped.
  Eigen::Vector2d body_centre{0, 0};  ///< m, lidar frame
  double body_radius{0};              ///< m, 0: keep every reading
};

class OccupancyMapper {
 public:
  /// @throws std::invalid_argument if the resolution or rectangle is bad.
  explicit OccupancyMapper(const MapperConfig& config);

  /// Folds one scan, taken at `lidar` (the lidar's pose, not the base's),
  /// into the map. A reading at or beyond range_max (or infinite) frees
  /// the cells up to range_max, unless a beam within two of it returned:
  /// then it is a dropout and frees the cells only up to a cell short of
  /// the nearest such return. A NaN or a reading under range_min teaches
  /// nothing, nor does a scan from a pose that is not finite.
  void integrate(const Pose2& lidar, const Scan& scan);

  /// Counts the cells of a disc as seen free once: where the robot stands
  /// nothing else can be, though its own lidar never looks there.
  void observe_free_disc(const Eigen::Vector2d& centre, double radius);

  /// Starts over from a saved map: its shape, and each known cell's
  /// probability as log-odds (clamped); unknown cells stay unobserved.
  void seed(const grid::OccupancyGrid& map);

  /// The map as nav_msgs/OccupancyGrid values: -1 where no beam has been,
  /// 0 free, 100 occupied, and in between the probability in percent.
  grid::OccupancyGrid occupancy() const;

  const grid::GridInfo& info() const { return info_; }
  /// Log-odds per cell (0 = never observed).
  const std::vector<float>& log_odds() const { return log_odds_; }
  /// Cell updates made so far (each crossed or hit cell of each beam counts one).
  std::uint64_t cells_updated() const { return cells_updated_; }
  std::uint64_t scans_integrated() const { return scans_; }

 private:
  /// False if that would make the grid larger than max_extent.
  bool grow_to_contain(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
  void update(int index, float delta);

  MapperConfig config_;
  grid::GridInfo info_;
  std::vector<float> log_odds_;
  std::vector<std::uint8_t> seen_;
  std::uint64_t cells_updated_{0};
  std::uint64_t scans_{0};
};

}  // namespace tiago::mapping
