#pragma once
/// @file
/// Where the base is, from its wheel odometry and the gps and compass: an
/// extended Kalman filter on (x, y, yaw). The odometry moves the estimate
/// between two samples, exactly as far as the wheels turned, and grows its
/// uncertainty with the distance each wheel travelled (a wheel a fraction
/// larger or smaller than its nominal radius); each gps and compass sample
/// then pulls it towards the reading by how much the two are trusted. A
/// robot that stands still averages its readings (1 cm per gps sample, a
/// few mm after a second), and one that drives keeps the odometry's
/// smoothness without its drift. Knows nothing of DDS.

#include "common/robot/robot_description.hpp"

#include <Eigen/Core>

#include <optional>

namespace tiago::robot {

/// A pose in the plane: x, y (m) and the heading (rad, counter-clockwise from +x).
struct PlanarPose {
  double x{0}, y{0}, yaw{0};
};

class PoseFilter {
 public:
  /// The wheel separation from `base`; how far the gps, the compass and
  /// the odometry are trusted from `noise` (a sigma of 0 is read as 1 mm,
  /// 1 mrad or 0.1 % of the distance: exact readings stay exact).
  PoseFilter(const Base& base, const Localisation& noise);

  /// Folds in one sample: `odometry`, the base's pose as its wheels
  /// integrate it (its own frame, any origin), and the gps and compass
  /// readings taken at the same time. The first sample sets the estimate.
  /// Returns the estimate.
  const PlanarPose& step(const PlanarPose& odometry, double gps_x, double gps_y, double compass_yaw);

  /// Nothing before the first step().
  std::optional<PlanarPose> estimate() const;
  /// Covariance of (x, y, yaw), m^2 and rad^2.
  const Eigen::Matrix3d& covariance() const { return covariance_; }

 private:
  void predict(const PlanarPose& odometry);
  void correct(double gps_x, double gps_y, double compass_yaw);

  double separation_, gps_var_, compass_var_, wheel_sigma_;
  bool started_{false};
  PlanarPose odometry_;  ///< the odometry of the last sample
  PlanarPose pose_;
  Eigen::Matrix3d covariance_{Eigen::Matrix3d::Zero()};
};

}  // namespace tiago::robot
