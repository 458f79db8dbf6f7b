#include "common/robot/pose_filter.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tiago::robot {

namespace {

double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

// A wheel's radius error is the same sample after sample, not independent:
// over the samples of a second of driving (100 at the 10 ms control period)
// it adds up like this many independent ones would, each as large as one
// sample's. Counting it so keeps the filter trusting the gps enough to
// follow it within about a tenth of the gps's sigma while driving.
constexpr double kCorrelatedSamples = 100;

}  // namespace

PoseFilter::PoseFilter(const Base& base, const Localisation& noise)
    : separation_(base.wheel_separation),
      gps_var_(std::pow(std::max(noise.gps_sigma, 1e-3), 2)),
      compass_var_(std::pow(std::max(noise.compass_sigma, 1e-3), 2)),
      wheel_sigma_(std::max(noise.odometry_sigma, 1e-3)) {}

std::optional<PlanarPose> PoseFilter::estimate() const {
  if (!started_) return std::nullopt;
  return pose_;
}

const PlanarPose& PoseFilter::step(const PlanarPose& odometry, double gps_x, double gps_y, double compass_yaw) {
  if (!started_) {
    started_ = true;
    odometry_ = odometry;
    pose_ = {gps_x, gps_y, wrap(compass_yaw)};
    covariance_ = Eigen::Vector3d(gps_var_, gps_var_, compass_var_).asDiagonal();
    return pose_;
  }
  predict(odometry);
  correct(gps_x, gps_y, compass_yaw);
  return pose_;
}

void PoseFilter::predict(const PlanarPose& odometry) {
  // The move since the last sample, in the base's frame then.
  const double c0 = std::cos(odometry_.yaw), s0 = std::sin(odometry_.yaw);
  const double ox = odometry.x - odometry_.x, oy = odometry.y - odometry_.y;
  const double fwd = c0 * ox + s0 * oy, side = -s0 * ox + c0 * oy;
  const double turn = wrap(odometry.yaw - odometry_.yaw);
  odometry_ = odometry;

  const double c = std::cos(pose_.yaw), s = std::sin(pose_.yaw);
  Eigen::Matrix3d f = Eigen::Matrix3d::Identity();
  f(0, 2) = -s * fwd - c * side;
  f(1, 2) = c * fwd - s * side;
  pose_.x += c * fwd - s * side;
  pose_.y += s * fwd + c * side;
  pose_.yaw = wrap(pose_.yaw + turn);

  // Each wheel's distance off by a fraction wheel_sigma_ of it: the error
  // of the distance driven and of the turn, then in the world's frame.
  const double along = std::copysign(std::hypot(fwd, side), fwd);
  const double left = along - turn * separation_ / 2, right = along + turn * separation_ / 2;
  const double k = wheel_sigma_ * wheel_sigma_ * kCorrelatedSamples;
  Eigen::Matrix2d wheel;
  wheel << k * (left * left + right * right) / 4, k * (right * right - left * left) / (2 * separation_),
      k * (right * right - left * left) / (2 * separation_), k * (left * left + right * right) / (separation_ * separation_);
  const double mid = pose_.yaw - turn / 2;
  Eigen::Matrix<double, 3, 2> g;
  g << std::cos(mid), 0, std::sin(mid), 0, 0, 1;
  covariance_ = f * covariance_ * f.transpose() + g * wheel * g.transpose();
}

void PoseFilter::correct(double gps_x, double gps_y, double compass_yaw) {
  const Eigen::Vector3d innovation(gps_x - pose_.x, gps_y - pose_.y, wrap(compass_yaw - pose_.yaw));
  const Eigen::Matrix3d s = covariance_ + Eigen::Matrix3d(Eigen::Vector3d(gps_var_, gps_var_, compass_var_).asDiagonal());
  const Eigen::Matrix3d gain = covariance_ * s.inverse();
  const Eigen::Vector3d change = gain * innovation;
  pose_.x += change.x();
  pose_.y += change.y();
  pose_.yaw = wrap(pose_.yaw + change.z());
  covariance_ = (Eigen::Matrix3d::Identity() - gain) * covariance_;
  covariance_ = (covariance_ + covariance_.transpose()) / 2;
}

}  // namespace tiago::robot
