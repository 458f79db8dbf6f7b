#pragma once
/// @file
/// From a blob and the depth image to an object's position in the world:
/// each pixel back-projected with the camera's intrinsics and pose, and for
/// a cylinder (a jar) the vertical axis fitted to the visible surface.
/// Knows nothing of DDS.

#include "services/perception/colour_segmentation.hpp"

#include <Eigen/Geometry>

#include <optional>

namespace tiago::perception {

/// A pinhole camera with square pixels; the camera frame is x forward,
/// y left, z up (the head_camera_link convention), and depth is along x.
struct CameraModel {
  int width{320}, height{240};
  double fx{0}, fy{0}, cx{0}, cy{0};
  double depth_min{0.3}, depth_max{8.0};  ///< m
  Eigen::Isometry3d camera_in_world{Eigen::Isometry3d::Identity()};

  /// The point seen at pixel (u, v) at `depth` m, in the world frame.
  Eigen::Vector3d point(double u, double v, double depth) const;
  /// Where a world point appears: (u, v, depth), the inverse of point();
  /// nothing if it is behind the camera.
  std::optional<Eigen::Vector3d> project(const Eigen::Vector3d& world) const;
};

/// Whether the camera saw through `world` (m): it is in view, at least
/// `border` px inside the image, and every pixel of the 3 x 3 round it
/// measured a depth more than `beyond` m past it (a NaN, nothing in range,
/// says nothing).
bool sees_through(const float* depth, const CameraModel& camera, const Eigen::Vector3d& world, double beyond,
                  int border = 2);

/// The intrinsics of a camera `width` x `height` px with a horizontal field of view `hfov` (rad).
CameraModel pinhole(int width, int height, double hfov);

/// One sighting of an object.
struct Observation {
  std::size_t class_index{0};
  Eigen::Vector3d position{0, 0, 0};  ///< world, m: on the axis, at its centre (ColourClass::height) or the middle height of what is visible
  double sigma{0};                    ///< m, 1-sigma
  PixelBox box;
  int pixels{0};                      ///< with a valid depth
  /// Cut by the image's border or by something nearer (another jar, the
  /// arm): what is seen of it is not all of it, and its place is biased
  /// towards what is; its sigma is then at least kPartialSigma (the
  /// tracker lets it start a track, never join one). Something nearer
  /// only beside a cylinder whose whole width is seen (spans_width) cut
  /// nothing off it.
  bool partial{false};
};

/// m: the sigma of a partial sighting, so that a track it starts gives
/// way to the whole sightings that join it later.
constexpr double kPartialSigma = 0.03;
/// m: a neighbouring pixel this much nearer than a blob's is in front of it.
constexpr double kOccluderStep = 0.03;

/// What may cut part of a blob off: the image's border, or a pixel not in
/// it with a depth more than kOccluderStep nearer than its own (something
/// in front), left or right of it (`side`) or above it. Below a jar is the
/// surface it stands on, nearer the camera than its foot seen from above.
struct Cuts {
  bool border{false}, side{false}, above{false};
  bool any() const { return border || side || above; }
};
Cuts cuts(const Blob& blob, const float* depth, const CameraModel& camera);

/// Whether the points seen of an upright cylinder of radius `r` with its
/// axis at `axis` (the floor plan, world, m) span its whole width as seen
/// from `eye`, less `slack` m: whatever stands beside it in the image then
/// hid none of it.
bool spans_width(const std::vector<Eigen::Vector2d>& seen, const Eigen::Vector2d& axis, const Eigen::Vector2d& eye,
                 double r, double slack);

/// Places `blob` in the world from `depth` (m, one float a pixel, NaN where
/// nothing is in range). Nothing if too few of its pixels have a depth.
std::optional<Observation> locate(const Blob& blob, const ColourClass& c, const float* depth, const CameraModel& camera);

}  // namespace tiago::perception
