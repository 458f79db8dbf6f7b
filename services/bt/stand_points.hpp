#pragma once
/// @file
/// Where the robot stands to work on a target (grasp a jar, place one, look
/// at a worktop): candidate base poses on rings round the target, facing
/// it, kept when the configuration space lets the robot's centre be there
/// (and at the point it backs off to), when the floor joins them to the
/// robot, and when the caller's reach check (the arm's IK and motion check,
/// or a view's range) accepts them. The cheapest wins: walk length plus the
/// arm's cost. Knows nothing of DDS.
///
/// The configuration space keeps the centre a margin further from things
/// than the footprint needs, so that the base can turn with the tucked
/// elbow out. A pose in that margin may still be a stand pose when the
/// caller's footprint check clears it: the robot drives to a pose on its
/// line that the configuration space allows, then straight in, without
/// turning (Stand::approach, Stand::closer). A jar at the back of a
/// worktop, or in the corner where two meet, is reached so.

#include "common/grid/grid.hpp"

#include <Eigen/Core>

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace tiago::bt {

struct StandConfig {
  double min_distance{0.45};   ///< m from the target to the base centre
  double max_distance{1.05};   ///< m
  double distance_step{0.05};  ///< m between rings
  int directions{48};          ///< candidate directions round the target, on each ring
  /// Finer directions, in each of which the nearest pose the robot fits in
  /// (nearest_step at a time from min_distance) is a candidate too; 0: none.
  int nearest_directions{144};
  double nearest_step{0.01};   ///< m
  std::vector<double> yaw_offsets{0.0, -0.25, 0.25};  ///< rad: the base's heading less the heading that faces the target
  int max_cspace{80};          ///< highest cspace value a stand pose may have (100: the footprint touches)
  double back_off{0.2};        ///< m behind the pose (along its heading) that must be free too
  /// Candidates given to the reach check, cheapest walk first, in each
  /// pass (the poses outside the margin, then the ones in it).
  int max_checks{40};
  /// Directions from the target fall in this many sectors; once the reach
  /// check has refused `sector_refusals` candidates of a sector, its others
  /// wait until every other sector's have been checked: a neighbouring jar
  /// that blocks the side the robot comes from does not spend every check.
  int sectors{8};
  int sector_refusals{3};
  int enough{4};               ///< stop checking after this many pass
  double arm_weight{0.3};      ///< m of walk that one unit of the reach check's cost is worth
  double cspace_weight{0.5};   ///< m of walk that a cspace value of 99 is worth
  /// Beyond this distance from the target the arm works stretched out,
  /// where its joint-space moves stray furthest from straight lines: each
  /// m further costs reach_weight m of walk.
  double comfortable{0.65};
  double reach_weight{2.0};
  /// m: how far a stand pose in the configuration space's margin may be
  /// from the pose it is driven to straight from; less than back_off, so
  /// that backing off leaves the margin.
  double approach{0.15};
  /// Highest cspace value of the pose such an approach starts from: the
  /// planner's paths end and turn anywhere outside the pass-only band, and
  /// a jar in the corner of two worktops is within reach only from the
  /// corner of that floor.
  int approach_cspace{grid::kHighestCost};
  /// The passes that run: the candidates outside the configuration space's
  /// margin, then, if none of them passed, those in it.
  bool outside{true};
  bool inside{true};
  /// Candidates whose cost before the arm's term is not below this are not
  /// given to the reach check: the caller has a stand this cheap already
  /// (PlaceSpot, from the spots it rated before). The arm's term is never
  /// negative, so they could not beat it.
  double beat{std::numeric_limits<double>::infinity()};
};

/// A base pose and what it costs.
struct Stand {
  Eigen::Vector3d pose{0, 0, 0};  ///< x, y, yaw (world, m, rad)
  /// Where to drive to, then `closer` m straight ahead to `pose` (the pose
  /// itself and 0 when the configuration space allows it).
  Eigen::Vector3d approach{0, 0, 0};
  double closer{0};
  double walk{0};                 ///< m from the robot over free floor
  double arm{0};                  ///< the reach check's cost
  double cost{0};  ///< walk + arm_weight * arm + cspace_weight * cspace / 99 + reach_weight * (d - comfortable)+
};

struct StandChoice {
  std::optional<Stand> best;
  int candidates{0}, free{0}, reachable{0}, checked{0}, passed{0};
  std::string last_refusal;  ///< the reach check's reason for the last candidate it refused
  /// The reach check's reasons by kind (refusal_kind), most frequent first.
  std::vector<std::pair<std::string, int>> refusals;
};

/// A refusal's kind: its text with every number written '#', so that one
/// cause met at several poses counts once.
std::string refusal_kind(const std::string& why);

/// The reach check: the arm's cost from base pose (x, y, yaw), or nothing
/// with the reason in `why`.
using ReachCheck = std::function<std::optional<double>(const Eigen::Vector3d& pose, std::string& why)>;

/// Whether the robot's footprint, with a clearance, touches nothing it
/// knows with its centre at a world point (x, y).
using FootprintCheck = std::function<bool(const Eigen::Vector2d& centre)>;

/// Chooses a stand pose round `target` (world x, y). `walk` holds walk
/// lengths from the robot (walk_distances in frontiers.hpp) on `cspace`'s
/// grid. With `footprint`, poses in the configuration space's margin that
/// it clears are candidates too, approached straight.
StandChoice choose_stand(const grid::OccupancyGrid& cspace, const grid::Grid<float>& walk,
                         const Eigen::Vector2d& target, const StandConfig& config, const ReachCheck& reach,
                         const FootprintCheck& footprint = {});

/// "no stand-point within 0.95 m ...": why a choice found nothing, for the log
/// and the tree's failure, with the two commonest refusals and the last.
/// `what` names the work ("an IK solution for the grasp").
std::string explain(const StandChoice& c, const StandConfig& config, const std::string& what);

}  // namespace tiago::bt
