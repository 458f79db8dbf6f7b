// The height map on depth images: synthetic ones (a floor and boxes, ray
// cast here, so every expected height is exact) and the simulator's own
// camera (tiago::sim_core in this process, sensor noise on) looking at the
// kitchen table and its chairs from the start.
#include "services/perception/height_map.hpp"
#include "services/perception/perception_config.hpp"
#include "services/perception/robot_body.hpp"
#include "simulator/simulation.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

namespace tiago::perception {
namespace {

const std::string kWorld = TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml";
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

/// An axis-aligned box of the world, m.
struct Box3 {
  Eigen::Vector3d lo, hi;
};

/// The stock head camera (320 x 240, 1.04 rad) at `position`, turned by
/// `yaw` and looking down by `pitch` rad.
CameraModel camera_at(const Eigen::Vector3d& position, double yaw, double pitch) {
  CameraModel c = pinhole(320, 240, 1.04);
  c.camera_in_world = Eigen::Translation3d(position) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY());
  return c;
}

/// The world direction of pixel (u, v)'s ray, scaled so that its depth
/// (along the camera's x) is the ray's parameter.
Eigen::Vector3d ray(const CameraModel& c, int u, int v) {
  return c.camera_in_world.linear() * Eigen::Vector3d(1, -(u - c.cx) / c.fx, -(v - c.cy) / c.fy);
}

/// The depth image of a floor at `floor_z` and `boxes`: NaN where a ray
/// meets nothing.
std::vector<float> render(const CameraModel& c, const std::vector<Box3>& boxes, double floor_z = 0) {
  std::vector<float> depth(static_cast<std::size_t>(c.width * c.height), kNaN);
  const Eigen::Vector3d o = c.camera_in_world.translation();
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const Eigen::Vector3d d = ray(c, u, v);
      double best = d.z() < 0 ? (floor_z - o.z()) / d.z() : INFINITY;
      for (const auto& b : boxes) {
        // Slabs (Kay and Kajiya 1986).
        double t0 = -INFINITY, t1 = INFINITY;
        for (int a = 0; a < 3; ++a) {
          const double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
          t0 = std::max(t0, std::min(ta, tb));
          t1 = std::min(t1, std::max(ta, tb));
        }
        if (t0 <= t1 && t0 > 0) best = std::min(best, t0);
      }
      if (best < 8.0) depth[static_cast<std::size_t>(v * c.width + u)] = static_cast<float>(best);
    }
  return depth;
}

/// A grid over [-5, 5]^2 so that no test point falls off it.
HeightMapConfig wide() {
  HeightMapConfig h;
  h.min = {-5, -5};
  h.max = {5, 5};
  return h;
}

const RobotBody kNoBody{{-10, -10}, 0, {}};
/// 1.2 m up at the origin, facing +x, 0.6 rad down: floor from x = 0.77 m.
const CameraModel kCamera = camera_at({0, 0, 1.2}, 0, 0.6);
/// 0.5 m high, 1.0..1.3 m ahead of kCamera.
const Box3 kBox{{1.0, -0.15, 0}, {1.3, 0.15, 0.5}};

bool inside(const Eigen::Vector2d& p, const Box3& b, double grow) {
  return p.x() > b.lo.x() - grow && p.x() < b.hi.x() + grow && p.y() > b.lo.y() - grow && p.y() < b.hi.y() + grow;
}

/// Counts of the seen cells whose centres lie in `b` shrunk by `shrink` m,
/// and how many of them read `height` within `tol`.
struct Tally {
  int cells{0}, seen{0}, matching{0};
};
Tally tally(const HeightMap& m, const Box3& b, double shrink, double height, double tol) {
  Tally t;
  for (std::size_t i = 0; i < m.info().size(); ++i) {
    const auto cell = m.info().cell(static_cast<int>(i));
    if (!inside(m.info().centre(cell), b, -shrink)) continue;
    ++t.cells;
    if (const auto h = m.height(cell)) {
      ++t.seen;
      if (std::abs(*h - height) <= tol) ++t.matching;
    }
  }
  return t;
}

/// The highest seen cell outside `b` grown by `grow` m.
double highest_outside(const HeightMap& m, const Box3& b, double grow, int* seen = nullptr) {
  double top = -INFINITY;
  int n = 0;
  for (std::size_t i = 0; i < m.info().size(); ++i) {
    const auto cell = m.info().cell(static_cast<int>(i));
    const auto h = m.height(cell);
    if (!h || inside(m.info().centre(cell), b, grow)) continue;
    top = std::max(top, *h);
    ++n;
  }
  if (seen) *seen = n;
  return top;
}

TEST(HeightMap, AFloorWithABoxReadsTheBoxTopOnItAndZeroAround) {
  HeightMap m(wide());
  const auto depth = render(kCamera, {kBox});
  const auto update = m.integrate(depth.data(), kCamera, kNoBody);
  EXPECT_GT(update.points, 10000);
  const double res = m.info().resolution;
  // The box's cells, but for the rim whose cells the box only partly covers.
  const auto top = tally(m, kBox, res, 0.5, 1e-3);
  EXPECT_GE(top.seen, 0.9 * top.cells) << "the top is in view";
  EXPECT_EQ(top.matching, top.seen) << "every seen cell of the box reads its top, 0.5 m";
  int floor_cells = 0;
  EXPECT_LT(highest_outside(m, kBox, res, &floor_cells), 1e-3) << "the floor reads 0";
  EXPECT_GT(floor_cells, 1000);
  EXPECT_TRUE(m.height_at({1.15, 0.0}).has_value());
  EXPECT_FALSE(m.height_at({0.0, 0.0}).has_value()) << "under the camera, out of its view: unseen";
}

TEST(HeightMap, InvalidAndFarDepthIsIgnored) {
  auto config = wide();
  config.max_range = 2.0;
  HeightMap m(config);
  // Nothing valid: nothing seen.
  for (float bad : {0.0f, kNaN, std::numeric_limits<float>::infinity(), -1.0f, 5.0f}) {
    std::vector<float> depth(320 * 240, bad);
    const auto update = m.integrate(depth.data(), kCamera, kNoBody);
    EXPECT_EQ(update.points, 0) << bad;
    EXPECT_EQ(update.cells, 0) << bad;
  }
  for (float h : m.heights()) ASSERT_TRUE(std::isnan(h));
  // A floor, part of it beyond 2 m, and a few pixels spoilt: exactly the
  // sampled pixels with a depth in [min_range, max_range] are points.
  auto depth = render(kCamera, {});
  const int s = config.stride;
  int spoilt = 0;
  const float bad[] = {0.0f, kNaN, std::numeric_limits<float>::infinity(), 0.1f, 4.0f};
  const int last_row = s / 2 + s * ((239 - s / 2) / s);
  for (int i = 0; i < 50; ++i) {
    // Sampled pixels of the near floor, in the bottom rows.
    const int v = last_row - s * (i % 10), u = s / 2 + s * 7 * (i / 10);
    const std::size_t px = static_cast<std::size_t>(v * 320 + u);
    ASSERT_LT(depth[px], 2.0f);
    depth[px] = bad[i % 5];
    ++spoilt;
  }
  int expected = 0, far = 0;
  for (int v = s / 2; v < 240; v += s)
    for (int u = s / 2; u < 320; u += s) {
      const float d = depth[static_cast<std::size_t>(v * 320 + u)];
      if (d >= 0.3f && d <= 2.0f) ++expected;
      if (d > 2.0f) ++far;
    }
  ASSERT_GT(far, 1000) << "part of the floor is beyond max_range";
  const auto update = m.integrate(depth.data(), kCamera, kNoBody);
  EXPECT_EQ(update.points, expected);
  EXPECT_GT(spoilt, 0);
  // The far floor, along the optical axis 1.76 m ahead but 2.6 m and more
  // beyond the image's top rows, stays unseen.
  EXPECT_FALSE(m.height_at({3.0, 0.0}).has_value());
  EXPECT_TRUE(m.height_at({1.2, 0.0}).has_value());
}

TEST(HeightMap, ASingleOutlierPixelCreatesNoObstacle) {
  auto depth = render(kCamera, {});
  // A sampled pixel whose depth is short: a point 0.5 m above the floor.
  const int u = 161, v = 121;
  const double dz = ray(kCamera, u, v).z();
  depth[static_cast<std::size_t>(v * 320 + u)] = static_cast<float>((0.5 - 1.2) / dz);
  const Eigen::Vector3d stray = kCamera.point(u, v, (0.5 - 1.2) / dz);
  ASSERT_NEAR(stray.z(), 0.5, 1e-6);

  HeightMap robust(wide());
  robust.integrate(depth.data(), kCamera, kNoBody);
  const Box3 none{{99, 99, 0}, {99, 99, 0}};
  EXPECT_LT(highest_outside(robust, none, 0), 1e-3) << "one point is no obstacle";

  // The same frame with a height of one point a cell: the point shows.
  auto single = wide();
  single.min_points = 1;
  HeightMap naive(single);
  naive.integrate(depth.data(), kCamera, kNoBody);
  ASSERT_TRUE(naive.height_at(stray.head<2>()).has_value());
  EXPECT_NEAR(*naive.height_at(stray.head<2>()), 0.5, 1e-6);
}

TEST(HeightMap, ACellSeenAgainWithoutTheObjectGoesBackDown) {
  HeightMap m(wide());
  const double res = m.info().resolution;
  const auto with_box = render(kCamera, {kBox});
  m.integrate(with_box.data(), kCamera, kNoBody);
  const int seen = tally(m, kBox, res, 0.5, 1e-3).matching;
  ASSERT_GT(seen, 50);
  // Looking the other way (+y): the box's cells are not in the frame and
  // keep their height.
  const auto aside = camera_at({0, 0, 1.2}, M_PI / 2, 0.6);
  const auto floor_aside = render(aside, {});
  EXPECT_GT(m.integrate(floor_aside.data(), aside, kNoBody).cells, 500);
  EXPECT_EQ(tally(m, kBox, res, 0.5, 1e-3).matching, seen) << "cells out of view keep their height";
  // Back, and the box is gone (picked up): where the box stood is floor.
  const auto floor = render(kCamera, {});
  m.integrate(floor.data(), kCamera, kNoBody);
  const auto after = tally(m, kBox, res, 0.0, 1e-3);
  EXPECT_EQ(after.matching, after.seen);
  EXPECT_GE(after.seen, seen);
}

TEST(HeightMap, AFrameThatSeesOnlyTheFloorUnderATableLeavesTheTable) {
  // A table top (no legs) 1..2 m ahead, 0.70..0.74 m up.
  const Box3 table{{1.0, -0.4, 0.70}, {2.0, 0.4, 0.74}};
  HeightMap m(wide());
  const double res = m.info().resolution;
  const auto level = render(kCamera, {table});
  m.integrate(level.data(), kCamera, kNoBody);
  const int seen = tally(m, table, res, 0.74, 1e-3).matching;
  ASSERT_GT(seen, 200);
  // Looking down more steeply: the top is above the picture, the floor
  // under it (seen below its front edge) is in it.
  const auto down = camera_at({0, 0, 1.2}, 0, 0.86);
  const auto under = render(down, {table});
  HeightMap alone(wide());
  alone.integrate(under.data(), down, kNoBody);
  const auto floor_only = tally(alone, table, 2 * res, 0.0, 1e-3);
  ASSERT_GT(floor_only.matching, 100) << "the frame sees the floor in the table's cells";
  m.integrate(under.data(), down, kNoBody);
  EXPECT_EQ(tally(m, table, res, 0.74, 1e-3).matching, seen) << "the table stays";
}

TEST(HeightMap, PointsOverTheRobotAreDropped) {
  // The camera over the base, looking steeply down at the floor around it
  // and at the arm (a box 0.5..0.7 m up, inside the footprint).
  const auto camera = camera_at({0.05, 0, 1.1}, 0, 1.2);
  const Box3 arm{{0.1, -0.1, 0.5}, {0.25, 0.1, 0.7}};
  const auto depth = render(camera, {arm});
  const RobotBody body{{0, 0}, 0.265 + 0.05, {}};

  HeightMap m(wide());
  m.integrate(depth.data(), camera, body);
  const Box3 none{{99, 99, 0}, {99, 99, 0}};
  int seen = 0;
  EXPECT_LT(highest_outside(m, none, 0, &seen), 1e-3) << "the arm is no obstacle";
  EXPECT_GT(seen, 300) << "the floor beyond the footprint is seen";
  const double half_diagonal = m.info().resolution / std::sqrt(2.0);
  for (std::size_t i = 0; i < m.info().size(); ++i) {
    const auto cell = m.info().cell(static_cast<int>(i));
    if (!m.height(cell)) continue;
    EXPECT_GE((m.info().centre(cell) - body.centre).norm(), body.radius - half_diagonal);
  }

  // Without the footprint, the arm would be an obstacle.
  HeightMap blind(wide());
  blind.integrate(depth.data(), camera, kNoBody);
  EXPECT_NEAR(*blind.height_at({0.17, 0.0}), 0.7, 1e-3);
}

TEST(HeightMap, AnArmReachingBeyondTheFootprintIsDroppedByItsParts) {
  // A forearm 0.7..1.1 m ahead, 0.75..0.85 m up, over the floor.
  const Box3 arm{{0.7, -0.05, 0.75}, {1.1, 0.05, 0.85}};
  const auto depth = render(kCamera, {arm});
  RobotBody body{{0, 0}, 0.315, {}};
  HeightMap footprint_only(wide());
  footprint_only.integrate(depth.data(), kCamera, body);
  ASSERT_TRUE(footprint_only.height_at({0.9, 0.0}).has_value());
  EXPECT_NEAR(*footprint_only.height_at({0.9, 0.0}), 0.85, 1e-3) << "the footprint does not reach the arm";

  BodyPart forearm;
  forearm.kind = BodyPart::Kind::kBox;
  forearm.part_in_world.translation() = Eigen::Vector3d(0.9, 0, 0.8);
  forearm.half = Eigen::Vector3d(0.2, 0.05, 0.05) + Eigen::Vector3d::Constant(0.02);
  body.parts.push_back(forearm);
  HeightMap m(wide());
  m.integrate(depth.data(), kCamera, body);
  const Box3 none{{99, 99, 0}, {99, 99, 0}};
  int seen = 0;
  EXPECT_LT(highest_outside(m, none, 0, &seen), 1e-3) << "the arm is no obstacle";
  EXPECT_GT(seen, 1000);
}

TEST(HeightMap, ADetectedJarsPointsAreLeftOutAndWhatStandsBesideItIsKept) {
  // A jar (as a 9 cm square column, 11.5 cm tall) and, 4 cm from its side,
  // a box: the frame's pose is 2 cm off, so the jar's points land 2 cm
  // aside of where it stands, where the frame's sighting of it is too.
  const Box3 jar{{1.105, -0.045, 0}, {1.195, 0.045, 0.115}};
  const Box3 box{{1.235, -0.1, 0}, {1.315, 0.1, 0.3}};
  const auto depth = render(camera_at({0, 0.02, 1.2}, 0, 0.6), {jar, box});
  const Column sighting{{1.15, -0.02}, 0.045 + 0.03, -0.02 + 0.115 + 0.03};

  HeightMap m(wide()), blind(wide());
  m.integrate(depth.data(), kCamera, kNoBody, {sighting});
  blind.integrate(depth.data(), kCamera, kNoBody);
  double jar_top = 0, box_top = 0, blind_jar_top = 0;
  for (std::size_t i = 0; i < m.info().size(); ++i) {
    const auto cell = m.info().cell(static_cast<int>(i));
    const Eigen::Vector2d c = m.info().centre(cell);
    const bool near_jar = (c - sighting.centre).norm() < 0.1, on_box = inside(c, box, 0.0);
    if (const auto h = m.height(cell)) {
      if (near_jar && !on_box) jar_top = std::max(jar_top, *h);
      if (on_box) box_top = std::max(box_top, *h);
    }
    if (const auto h = blind.height(cell); h && near_jar && !on_box) blind_jar_top = std::max(blind_jar_top, *h);
  }
  EXPECT_GT(blind_jar_top, 0.1) << "without the column the jar's points make cells";
  EXPECT_LT(jar_top, 0.01) << "with it, round the jar only the floor is seen";
  EXPECT_NEAR(box_top, 0.3, 1e-3) << "the box beside the jar is kept";
}

TEST(BodyPart, HoldsWhatIsInsideItsShape) {
  BodyPart p;
  p.part_in_world = Eigen::Translation3d(1, 0, 0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  p.half = {0.1, 0.1, 0.3};
  p.kind = BodyPart::Kind::kCylinder;  // its axis along world -y
  EXPECT_TRUE(p.contains({1, 0.25, 0}));
  EXPECT_FALSE(p.contains({1, 0, 0.25}));
  EXPECT_FALSE(p.contains({1, 0.35, 0}));
  p.kind = BodyPart::Kind::kBox;
  EXPECT_TRUE(p.contains({1.09, -0.29, 0.09}));
  EXPECT_FALSE(p.contains({1.11, 0, 0}));
  p.kind = BodyPart::Kind::kSphere;
  EXPECT_TRUE(p.contains({1.07, 0.07, 0}));
  EXPECT_FALSE(p.contains({1.08, 0.08, 0}));
  EXPECT_NEAR(p.bounding_radius(), 0.1, 1e-12);
}

TEST(HeightMap, CentimetresAreRoundedClampedAndMinusOneWhereUnseen) {
  // 2 m up: the top of a 1.5 m box is in view, and the floor is 3 cm below 0.
  const auto camera = camera_at({0, 0, 2.0}, 0, 0.6);
  const Box3 tall{{1.0, -0.15, -0.03}, {1.3, 0.15, 1.5}};
  const Box3 low{{2.0, -0.6, -0.03}, {2.3, -0.3, 0.744}};
  const auto depth = render(camera, {tall, low}, -0.03);
  auto config = wide();
  config.stride = 1;  // 2.5 m away, every pixel: enough points a cell
  config.ceiling = 3.0;  // the encoding's clamp, not the ceiling, is tested here
  HeightMap m(config);
  m.integrate(depth.data(), camera, kNoBody);
  const auto cm = m.centimetres();
  EXPECT_EQ(cm.info, m.info());
  auto at = [&](double x, double y) { return cm.data[static_cast<std::size_t>(cm.info.index(cm.info.cell_of({x, y})))]; };
  EXPECT_EQ(at(1.15, 0.0), 127) << "1.5 m, clamped";
  EXPECT_EQ(at(2.15, -0.45), 74) << "0.744 m";
  EXPECT_EQ(at(2.15, 0.45), 0) << "the floor, 3 cm below 0, clamped";
  EXPECT_EQ(at(-3.0, 0.0), grid::kUnknown) << "behind the camera";
  // Under the default ceiling (1.3 m) the box's top is left out: seen from
  // above, nothing of it is below the ceiling.
  config.ceiling = HeightMapConfig{}.ceiling;
  HeightMap capped(config);
  capped.integrate(depth.data(), camera, kNoBody);
  const auto low_cm = capped.centimetres();
  EXPECT_EQ(low_cm.data[static_cast<std::size_t>(low_cm.info.index(low_cm.info.cell_of({1.15, 0.0})))], grid::kUnknown);
  EXPECT_EQ(low_cm.data[static_cast<std::size_t>(low_cm.info.index(low_cm.info.cell_of({2.15, -0.45})))], 74);
}

TEST(HeightMap, AFrameCostsAFewMilliseconds) {
  const auto depth = render(kCamera, {kBox});
  // The stock robot under the camera, reaching out: its parts are tested.
  const robot::Kinematics k(robot::load_robot(robot::default_robot_file()));
  const auto body = robot_body(k, k.with_pose("reach_side", k.neutral()), 0, 0, 0, 0.05, 0.1);
  ASSERT_GT(body.parts.size(), 10u);
  for (int stride : {1, 2}) {
    auto config = wide();
    config.stride = stride;
    HeightMap m(config);
    constexpr int kFrames = 50;
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < kFrames; ++i) m.integrate(depth.data(), kCamera, body);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() / kFrames;
    std::cout << "stride " << stride << ": " << ms << " ms a 320 x 240 frame\n";
    // Loose: a shared machine, any build type. Release measures well under 1 ms.
    if (stride == 2) {
      EXPECT_LT(ms, 20.0);
    }
  }
}

TEST(HeightMap, RejectsAnEmptyRectangleAndARangeThatIsNone) {
  auto config = wide();
  config.max = {-5, 5};
  EXPECT_THROW(HeightMap{config}, std::invalid_argument);
  config = wide();
  config.max_range = 0.2;
  EXPECT_THROW(HeightMap{config}, std::invalid_argument);
  const auto dir = std::filesystem::temp_directory_path();
  const std::string classes = "classes:\n  - {label: honey}\n";
  std::ofstream(dir / "perception_height_box.yaml") << classes << "height_map: {min: [0, 0], max: [1, -1]}\n";
  EXPECT_THROW(load_perception_config(dir / "perception_height_box.yaml"), config::ConfigError);
  std::ofstream(dir / "perception_height_key.yaml") << classes << "height_map: {strde: 3}\n";
  EXPECT_THROW(load_perception_config(dir / "perception_height_key.yaml"), config::ConfigError);
  // The stock file's section is the struct's defaults.
  const auto stock = load_perception_config().height_map;
  const HeightMapConfig defaults;
  EXPECT_EQ(stock.resolution, defaults.resolution);
  EXPECT_EQ(stock.min, defaults.min);
  EXPECT_EQ(stock.max, defaults.max);
  EXPECT_EQ(stock.stride, defaults.stride);
  EXPECT_EQ(stock.max_range, defaults.max_range);
  EXPECT_EQ(stock.min_points, defaults.min_points);
  EXPECT_EQ(stock.publish_period, defaults.publish_period);
}

// The simulator's camera, with its depth noise, from the stock start with
// the head as in `look_at_counter`, the base turning on the spot towards
// the kitchen table: what the robot would see looking around before it
// places a jar.
TEST(HeightMapInKitchen, TheTableReadsItsTopAndTheChairBacksTheirs) {
  const auto world = sim::load_world(kWorld);
  sim::SimulationOptions noisy;
  noisy.sensor_noise = true;
  noisy.seed = 7;
  sim::Simulation s(world, robot::load_robot(robot::default_robot_file()), noisy);
  const auto& k = s.kinematics();
  const auto perception = load_perception_config();
  HeightMap m(perception.height_map);
  const auto& spec = s.description().camera;
  const auto start = world.robot_start;
  // The start pose (tucked, head level), then the head down as in
  // look_at_counter: a sweep of the base each.
  for (const char* pose : {"tucked", "look_at_counter"}) {
    Eigen::VectorXd q = k.with_pose(pose, k.with_pose("tucked", k.neutral()));
    std::vector<double> target(q.data(), q.data() + q.size());
    ASSERT_FALSE(s.command_joints(k.joint_names(), target, {}).has_value());
    for (int i = 0; i < 600 && (s.joints().positions() - q).norm() > 1e-4; ++i) s.step(0.01);
    ASSERT_LT((s.joints().positions() - q).norm(), 1e-3);
    for (double yaw = -M_PI; yaw <= -M_PI / 3 + 1e-9; yaw += M_PI / 12) {
      s.teleport({start.x, start.y, yaw});
      const auto image = s.camera_image();
      // The camera placed as tiago_perception places it: gps, compass, joints.
      const auto seen = s.measured_pose();
      CameraModel camera = pinhole(spec.width, spec.height, spec.horizontal_fov);
      camera.camera_in_world =
          k.base_link_in_world(seen.x, seen.y, seen.yaw) * k.pose(spec.frame, s.joints().positions());
      const auto& h = perception.height_map;
      m.integrate(image.depth.data(), camera,
                  robot_body(k, s.joints().positions(), seen.x, seen.y, seen.yaw, h.body_margin, h.load_radius));
    }
  }
  const double res = m.info().resolution;
  // HEIGHT_MAP_DUMP=file.pgm: the map as a picture (north up, 20 + 200 x
  // height a grey level, 0 unseen), to look at when this test fails.
  if (const char* dump = std::getenv("HEIGHT_MAP_DUMP")) {
    std::ofstream f(dump);
    f << "P2\n" << m.info().width << " " << m.info().height << "\n255\n";
    for (int y = m.info().height - 1; y >= 0; --y) {
      for (int x = 0; x < m.info().width; ++x) {
        const auto h = m.height({x, y});
        f << (h ? std::clamp(static_cast<int>(20 + 200 * *h), 20, 255) : 0) << " ";
      }
      f << "\n";
    }
  }

  // The table top (x -1.15..-0.15, y -2.33..-0.53, z 0.74), but for its rim
  // and the chair backs' cells.
  const Box3 table{{-1.15, -2.33, 0}, {-0.15, -0.53, 0.74}};
  const auto top = tally(m, table, 2 * res, 0.74, 0.02);
  std::cout << "table: " << top.seen << " of " << top.cells << " cells seen, " << top.matching << " at 0.74 +- 0.02\n";
  EXPECT_GT(top.seen, top.cells / 3) << "much of the table is in view";
  EXPECT_GE(top.matching, 0.95 * top.seen);

  int backs_seen = 0;
  for (const auto& f : world.fixtures) {
    if (!f.name.ends_with("_back")) continue;
    // The back's footprint (a slab 0.04 x 0.42, turned with the chair) and
    // a cell around it.
    const Eigen::Vector2d c = f.pose.translation().head<2>();
    const Eigen::Vector2d half = f.size.head<2>() / 2 + Eigen::Vector2d::Constant(res);
    const Eigen::Matrix2d r = f.pose.linear().topLeftCorner<2, 2>();
    double highest = -INFINITY;
    for (std::size_t i = 0; i < m.info().size(); ++i) {
      const auto cell = m.info().cell(static_cast<int>(i));
      const Eigen::Vector2d local = r.transpose() * (m.info().centre(cell) - c);
      if (std::abs(local.x()) > half.x() || std::abs(local.y()) > half.y()) continue;
      if (const auto h = m.height(cell)) highest = std::max(highest, *h);
    }
    std::cout << f.name << ": highest " << highest << " m\n";
    if (!std::isfinite(highest)) continue;
    ++backs_seen;
    EXPECT_NEAR(highest, 0.90, 0.03) << f.name;
  }
  EXPECT_GE(backs_seen, 3) << "the backs of the chairs facing the robot are in view";
}

// The arm stretched out to the robot's right (reach_side), the head turned
// to look at it and the floor under it: the arm is the robot, not an
// obstacle.
TEST(HeightMapInKitchen, TheRobotsOwnArmReachingOutIsNoObstacle) {
  auto world = sim::load_world(kWorld);
  world.robot_start = {0.6, 0.2, 0.0};  // open floor to the right
  sim::Simulation s(world, robot::load_robot(robot::default_robot_file()));
  const auto& k = s.kinematics();
  Eigen::VectorXd q = k.with_pose("reach_side", k.with_pose("tucked", k.neutral()));
  q[k.joint_index("head_1_joint")] = -1.0;
  q[k.joint_index("head_2_joint")] = -0.6;
  std::vector<double> target(q.data(), q.data() + q.size());
  ASSERT_FALSE(s.command_joints(k.joint_names(), target, {}).has_value());
  for (int i = 0; i < 1000 && (s.joints().positions() - q).norm() > 1e-4; ++i) s.step(0.01);
  ASSERT_LT((s.joints().positions() - q).norm(), 1e-3);
  const auto image = s.camera_image();
  const auto& spec = s.description().camera;
  const auto pose = s.base_pose();
  CameraModel camera = pinhole(spec.width, spec.height, spec.horizontal_fov);
  camera.camera_in_world = k.base_link_in_world(pose.x, pose.y, pose.yaw) * k.pose(spec.frame, s.joints().positions());
  const auto h = load_perception_config().height_map;
  const auto body = robot_body(k, s.joints().positions(), pose.x, pose.y, pose.yaw, h.body_margin, h.load_radius);

  // The highest seen cell of the open floor around the base and to its
  // right (x 0.1..1.3, y -1.1..0.5: short of the counter, the fridge and
  // the chairs).
  auto highest_near = [&](const HeightMap& m, int* seen) {
    double top = -INFINITY;
    *seen = 0;
    for (std::size_t i = 0; i < m.info().size(); ++i) {
      const auto cell = m.info().cell(static_cast<int>(i));
      const auto v = m.height(cell);
      const Eigen::Vector2d c = m.info().centre(cell);
      if (!v || c.x() < 0.1 || c.x() > 1.3 || c.y() < -1.1 || c.y() > 0.5) continue;
      top = std::max(top, *v);
      ++*seen;
    }
    return top;
  };
  HeightMap footprint_only(h);
  footprint_only.integrate(image.depth.data(), camera, {body.centre, body.radius, {}});
  int seen = 0;
  EXPECT_GT(highest_near(footprint_only, &seen), 0.5) << "the arm is in the picture, beyond the footprint";
  HeightMap m(h);
  m.integrate(image.depth.data(), camera, body);
  EXPECT_LT(highest_near(m, &seen), 0.03) << "with its links' shapes, only the floor is left";
  EXPECT_GT(seen, 200);
}

}  // namespace
}  // namespace tiago::perception
