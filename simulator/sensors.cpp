#include "simulator/sensors.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace tiago::sim {

WorldScene make_world_scene(const World& world) {
  WorldScene ws;
  auto add = [&](Primitive p, const Rgb& c) {
    p.tag = static_cast<int>(ws.scene.size());
    ws.scene.add(p);
    ws.colours.push_back(c);
  };
  // The floor: the room's rectangle, its top face at z = 0.
  {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const Eigen::Vector2d c = (world.min + world.max) / 2, half = (world.max - world.min) / 2;
    T.translate(Eigen::Vector3d(c.x(), c.y(), -0.05));
    add(Primitive{Primitive::Shape::kBox, T, Eigen::Vector3d(half.x(), half.y(), 0.05), 0}, Rgb{0.76, 0.72, 0.66});
  }
  ws.first_fixture = static_cast<int>(ws.scene.size());
  for (const auto& f : world.fixtures) add(Primitive{Primitive::Shape::kBox, f.pose, f.size / 2, 0}, f.colour);
  ws.first_jar = static_cast<int>(ws.scene.size());
  for (const auto& j : world.jars) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(j.base + Eigen::Vector3d(0, 0, j.height / 2));
    T.rotate(Eigen::AngleAxisd(j.yaw, Eigen::Vector3d::UnitZ()));
    add(Primitive{Primitive::Shape::kCylinder, T, Eigen::Vector3d(j.radius, j.radius, j.height / 2), 0}, j.colour);
  }
  ws.first_box = static_cast<int>(ws.scene.size());
  for (const auto& b : world.boxes) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(b.base + Eigen::Vector3d(0, 0, b.size.z() / 2));
    T.rotate(Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()));
    add(Primitive{Primitive::Shape::kBox, T, b.size / 2, 0}, b.colour);
  }
  ws.scene.build();
  return ws;
}

std::vector<float> scan_lidar(const Scene& scene, const robot::Lidar& spec, const Eigen::Isometry3d& pose,
                              std::mt19937& rng, int skip) {
  std::vector<float> ranges(static_cast<std::size_t>(spec.beams));
  std::normal_distribution<double> noise(0.0, spec.noise_sigma > 0 ? spec.noise_sigma : 1.0);
  const double step = spec.beams > 1 ? spec.field_of_view / (spec.beams - 1) : 0.0;
  const auto eye = scene.eye(pose.translation());
  int last = -1;  // what the beam before hit
  for (int i = 0; i < spec.beams; ++i) {
    const double a = -spec.field_of_view / 2 + i * step;
    const Eigen::Vector3d dir = pose.linear() * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
    auto hit = scene.cast(eye, dir, spec.range_max, skip, last);
    last = hit ? hit->primitive : -1;
    double r = hit ? hit->distance : std::numeric_limits<double>::infinity();
    if (hit && spec.noise_sigma > 0) r = std::max(0.0, r + noise(rng));
    if (hit && spec.dropout > 0 && std::uniform_real_distribution<double>(0, 1)(rng) < spec.dropout)
      r = std::numeric_limits<double>::infinity();
    ranges[static_cast<std::size_t>(i)] = static_cast<float>(r);
  }
  return ranges;
}

Pinhole pinhole(const robot::Camera& spec) {
  const double fx = (spec.width / 2.0) / std::tan(spec.horizontal_fov / 2);
  return {spec.width, spec.height, fx, fx, (spec.width - 1) / 2.0, (spec.height - 1) / 2.0};
}

namespace {

/// One camera frame's constants and where its pixels go. Each rendering
/// thread works on its own copy: reading constants that share a cache line
/// with another thread's stack made two threads slower than one.
struct CameraFrame {
  const WorldScene* ws;
  const Scene::Eye* eye;
  Pinhole p;
  Eigen::Matrix3d R;
  Eigen::Vector3d light;
  double depth_min, depth_max;
  int skip;
  std::uint8_t* rgb;
  float* depth;

  /// Optical ray through image point (u, v): right is -y, down is -z.
  Eigen::Vector3d ray(double u, double v) const {
    return R * Eigen::Vector3d(1.0, -(u - p.cx) / p.fx, -(v - p.cy) / p.fy);
  }

  void pixel(int u, int v, const Scene::Bundle& bundle, int& last) const {
    const Eigen::Vector3d dir = ray(u, v).normalized();
    const double cos_axis = dir.dot(R.col(0));
    const auto hit = ws->scene.cast(*eye, bundle, dir, depth_max / cos_axis, skip, last);
    last = hit ? hit->primitive : -1;
    const std::size_t idx = static_cast<std::size_t>(v * p.width + u);
    Rgb c{0.62, 0.66, 0.70};  // the sky
    double shade = 1.0;
    if (hit) {
      const double z = hit->distance * cos_axis;
      if (z >= depth_min) depth[idx] = static_cast<float>(z);
      c = ws->colours[static_cast<std::size_t>(hit->primitive)];
      // Ambient plus Lambertian light: faces turned away are darker.
      shade = 0.45 + 0.55 * std::max(0.0, hit->normal.dot(light));
    }
    rgb[3 * idx + 0] = static_cast<std::uint8_t>(std::clamp(c.r * shade * 255.0, 0.0, 255.0));
    rgb[3 * idx + 1] = static_cast<std::uint8_t>(std::clamp(c.g * shade * 255.0, 0.0, 255.0));
    rgb[3 * idx + 2] = static_cast<std::uint8_t>(std::clamp(c.b * shade * 255.0, 0.0, 255.0));
  }

  /// Rows of tiles first_row, first_row + row_step, ... Each tile of kTile
  /// x kTile pixels casts against the few primitives its cone of rays can
  /// meet, so that a ray walks no hierarchy.
  void tiles(int first_row, int row_step) const {
    constexpr int kTile = 16;
    for (int v0 = first_row * kTile; v0 < p.height; v0 += row_step * kTile) {
      const int v1 = std::min(p.height, v0 + kTile);
      for (int u0 = 0; u0 < p.width; u0 += kTile) {
        const int u1 = std::min(p.width, u0 + kTile);
        // Half a pixel beyond the outer pixel centres, the cone holds every
        // ray of the tile; the farthest reach is along its most oblique corner.
        const std::array<Eigen::Vector3d, 4> corners{ray(u0 - 0.5, v0 - 0.5), ray(u1 - 0.5, v0 - 0.5),
                                                     ray(u1 - 0.5, v1 - 0.5), ray(u0 - 0.5, v1 - 0.5)};
        double reach = 0;
        for (const auto& c : corners) reach = std::max(reach, depth_max * c.norm());
        const auto bundle = ws->scene.bundle(*eye, corners, reach);
        for (int v = v0; v < v1; ++v) {
          int last = -1;  // what the pixel to the left hit
          for (int u = u0; u < u1; ++u) pixel(u, v, bundle, last);
        }
      }
    }
  }
};

}  // namespace

RgbdImage render_rgbd(const WorldScene& ws, const robot::Camera& spec, const Eigen::Isometry3d& cam, int skip) {
  const Pinhole p = pinhole(spec);
  RgbdImage img;
  img.width = p.width;
  img.height = p.height;
  img.rgb.assign(static_cast<std::size_t>(p.width * p.height * 3), 0);
  img.depth.assign(static_cast<std::size_t>(p.width * p.height), std::numeric_limits<float>::quiet_NaN());
  const auto eye = ws.scene.eye(cam.translation());
  const Eigen::Matrix3d R = cam.linear();
  const CameraFrame frame{&ws,  &eye,          p,    R, (R * Eigen::Vector3d(-0.3, 0.2, 1.0)).normalized(),
                          spec.depth_min, spec.depth_max, skip, img.rgb.data(), img.depth.data()};
  // Alternate rows of tiles on two threads: every pixel is its own pure
  // function, so the image is the same whatever the split.
  std::thread other([copy = frame] { copy.tiles(1, 2); });
  const CameraFrame mine = frame;
  mine.tiles(0, 2);
  other.join();
  return img;
}

RgbdImage render_top_down(const WorldScene& ws, const Eigen::Vector2d& min, const Eigen::Vector2d& max,
                          double mpp) {
  RgbdImage img;
  img.width = static_cast<int>(std::ceil((max.x() - min.x()) / mpp));
  img.height = static_cast<int>(std::ceil((max.y() - min.y()) / mpp));
  img.rgb.assign(static_cast<std::size_t>(img.width * img.height * 3), 0);
  img.depth.assign(static_cast<std::size_t>(img.width * img.height), std::numeric_limits<float>::quiet_NaN());
  const Eigen::Vector3d down(0, 0, -1);
  const Eigen::Vector3d light = Eigen::Vector3d(-0.3, 0.4, 1.0).normalized();
  constexpr double kTop = 1.35;  // under the wall cabinets, over the robot
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) {
      const Eigen::Vector3d origin(min.x() + (u + 0.5) * mpp, max.y() - (v + 0.5) * mpp, kTop);
      const auto hit = ws.scene.cast(origin, down, kTop + 1.0);
      const std::size_t idx = static_cast<std::size_t>(v * img.width + u);
      Rgb c{0.1, 0.1, 0.1};
      double shade = 1.0;
      if (hit) {
        c = ws.colours[static_cast<std::size_t>(hit->primitive)];
        shade = 0.55 + 0.45 * std::max(0.0, hit->normal.dot(light));
        img.depth[idx] = static_cast<float>(kTop - hit->distance);  // height of the surface
      }
      img.rgb[3 * idx + 0] = static_cast<std::uint8_t>(std::clamp(c.r * shade * 255.0, 0.0, 255.0));
      img.rgb[3 * idx + 1] = static_cast<std::uint8_t>(std::clamp(c.g * shade * 255.0, 0.0, 255.0));
      img.rgb[3 * idx + 2] = static_cast<std::uint8_t>(std::clamp(c.b * shade * 255.0, 0.0, 255.0));
    }
  }
  return img;
}

void write_png(const std::string& path, const RgbdImage& image) {
  cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(path, bgr)) throw std::runtime_error("cannot write " + path);
}

}  // namespace tiago::sim
