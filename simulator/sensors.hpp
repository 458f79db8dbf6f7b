#pragma once
/// @file
/// Ray-cast sensors over a Scene: the planar lidar and the RGB-D camera.
/// Pure functions of the scene and the sensor's pose; the simulator calls
/// them at each sensor's rate.

#include "common/robot/robot_description.hpp"
#include "simulator/raycast.hpp"
#include "simulator/world.hpp"

#include <cstdint>
#include <random>
#include <vector>

namespace tiago::sim {

/// The scene of a world's floor, fixed geometry and movable objects (jars
/// as cylinders, boxes as boxes), in that order of primitives.
struct WorldScene {
  Scene scene;
  int first_fixture{0};
  int first_jar{0};
  int first_box{0};
  std::vector<Rgb> colours;  ///< per primitive
};
WorldScene make_world_scene(const World& world);

/// One lidar sweep, counter-clockwise from -fov/2 (ROS LaserScan order).
/// Beams that hit nothing within range_max read +infinity. With noise_sigma
/// > 0, Gaussian noise from `rng` is added to each hit; with dropout > 0
/// that share of the hits reads +infinity. Primitive `skip`
/// (the body the scanner sits in) is transparent.
std::vector<float> scan_lidar(const Scene& scene, const robot::Lidar& spec, const Eigen::Isometry3d& sensor_in_world,
                              std::mt19937& rng, int skip = -1);

/// Intrinsics of a pinhole camera with square pixels.
struct Pinhole {
  int width, height;
  double fx, fy, cx, cy;
};
Pinhole pinhole(const robot::Camera& spec);

struct RgbdImage {
  int width{0}, height{0};
  std::vector<std::uint8_t> rgb;  ///< row-major, 3 bytes a pixel
  std::vector<float> depth;       ///< m along the optical axis; NaN where nothing is in range
};

/// Renders colour and depth. `camera_in_world`: x forward, y left, z up
/// (the head_camera_link convention). Colours are shaded by the angle to a
/// light from above and slightly behind the camera, so a surface's colour
/// varies as it would in a real image.
/// Primitive `skip` (the head the camera sits in) is transparent.
RgbdImage render_rgbd(const WorldScene& ws, const robot::Camera& spec, const Eigen::Isometry3d& camera_in_world,
                      int skip = -1);

/// A top-down "spectator" picture of the scene (orthographic, looking down
/// from just under the wall cabinets, 1.35 m), `metres_per_pixel` over the
/// rectangle [min, max]; image row 0 is the +y edge, so +x is right and +y
/// up as on a map. Each pixel has the colour of the topmost surface below.
RgbdImage render_top_down(const WorldScene& ws, const Eigen::Vector2d& min, const Eigen::Vector2d& max,
                          double metres_per_pixel);

/// Writes the colour of an image as a PNG.
/// @throws std::runtime_error if the file cannot be written.
void write_png(const std::string& path, const RgbdImage& image);

}  // namespace tiago::sim
