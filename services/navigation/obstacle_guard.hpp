#pragma once
/// @file
/// The reactive layer, from one lidar sweep. Its first duty: never drive
/// into something. It looks for points in the strip the robot's footprint
/// will sweep over while it brakes, ahead of it (behind, where the lidar is
/// blind, backing up is only allowed a short way). Its second: see that
/// something lies on the path ahead, early enough to go round it.
/// Knows nothing of DDS.

#include "services/mapping/occupancy_mapper.hpp"
#include "services/navigation/controller.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace tiago::navigation {

struct GuardConfig {
  double footprint_radius{0.265};      ///< m
  double stop_margin{0.02};            ///< m kept between the footprint and an obstacle
  double deceleration{0.39};           ///< m/s^2 the base can brake at (80 % of 5 rad/s^2 x 0.0985 m)
};

/// The sweep's returns as points in the world frame, for a base at `pose`
/// (where it was when the sweep was taken) with its lidar at
/// `lidar_in_base` (facing forward).
std::vector<Eigen::Vector2d> scan_points(const mapping::Scan& scan, const Pose2& pose,
                                         const Eigen::Vector2d& lidar_in_base);

/// Where the scanner is in the world for a base at `pose`.
Eigen::Vector2d scanner_at(const Pose2& pose, const Eigen::Vector2d& lidar_in_base);

/// The sweeps' returns as the guard needs them: each new sweep's, and the
/// earlier ones that now lie in the scanner's blind patch, nearer to it
/// than its minimum range. The scanner sits 0.06 m inside the footprint's
/// front edge and sees nothing within 0.2 m of itself: a chair leg the base
/// drives up to leaves the sweeps while still 0.14 m ahead of the
/// footprint, and the guard let the base drive into it (level 3, seed 20).
/// A remembered return stays while it is in the blind patch (nothing can
/// clear it there) and is forgotten once a sweep could see it again. It is
/// carried along with the base by the wheel odometry, not by the pose
/// estimate, whose gps corrections would move it a centimetre or two
/// against the robot.
class SweepMemory {
 public:
  explicit SweepMemory(const Eigen::Vector2d& lidar_in_base) : lidar_in_base_(lidar_in_base) {}
  /// The base moved at the wheel odometry's forward speed `v` (m/s) and
  /// turn rate `omega` (rad/s) for `dt` s.
  void moved(double v, double omega, double dt);
  /// A new sweep, taken with the base at `pose` (the pose estimate of its
  /// tick): its returns, in the world frame.
  const std::vector<Eigen::Vector2d>& update(const mapping::Scan& scan, const Pose2& pose);
  /// The returns of earlier sweeps in the newest one's blind patch, in the
  /// world frame of a base whose pose estimate is `pose` now.
  std::vector<Eigen::Vector2d> remembered(const Pose2& pose) const;

 private:
  Eigen::Vector2d lidar_in_base_;
  Pose2 odometry_;  ///< the base, integrated from the wheels since the start
  std::vector<Eigen::Vector2d> returns_;  ///< the newest sweep's, world frame
  /// The newest sweep's, and the remembered ones, in the odometry's frame.
  std::vector<Eigen::Vector2d> returns_odometry_, remembered_;
};

/// World points in the frame of a base at `pose` (x forward).
std::vector<Eigen::Vector2d> in_base_frame(const std::vector<Eigen::Vector2d>& points, const Pose2& pose);

/// The first of `points` (in the base frame) that the footprint, driving
/// forward on an arc of `curvature`, would come within `stop_margin` of,
/// and the distance (m) it can still drive before that; none within
/// `horizon` m: nullopt.
struct InTheWay {
  double distance{0};
  Eigen::Vector2d point{0, 0};
};
std::optional<InTheWay> first_in_the_way(const std::vector<Eigen::Vector2d>& points, const GuardConfig& c,
                                         double curvature = 0, double horizon = 3.0);

/// Distance (m) the robot can still drive forward on an arc of `curvature`
/// (1/m, positive to the left; 0 is straight ahead) before its footprint
/// comes within `stop_margin` of one of `points` (in the base frame);
/// infinity if none is in its way within `horizon` m.
double clearance_ahead(const std::vector<Eigen::Vector2d>& points, const GuardConfig& c, double curvature = 0,
                       double horizon = 3.0);

/// The fastest forward speed (m/s) from which the robot can still stop on
/// its arc with its margin kept, for a robot that means to drive
/// `remaining` m more: infinite when nothing lies ahead within that
/// distance (an obstacle beyond the goal is not in the way), 0 when it
/// must not move on.
double safe_speed(const std::vector<Eigen::Vector2d>& points, double remaining, const GuardConfig& c,
                  double curvature = 0);

/// Where a path is blocked: `along` is the distance along the path, from
/// the point `from` m along it, to the first place at which the footprint
/// (a disc of `radius` m) centred on the path would touch one of the
/// points; `point` is that point.
struct PathBlock {
  double along{0};
  Eigen::Vector2d point{0, 0};
};

/// The first block within `horizon` m ahead on `path`, if any.
std::optional<PathBlock> path_blocked_at(const std::vector<Eigen::Vector2d>& path, double from, double horizon,
                                         const std::vector<Eigen::Vector2d>& points, double radius);

}  // namespace tiago::navigation
