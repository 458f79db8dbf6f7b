#include "simulator/sensors.hpp"

#include "common/config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace tiago::sim {
namespace {

Eigen::Isometry3d at(double x, double y, double z, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(x, y, z));
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return T;
}

World kitchen() { return load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"); }
robot::RobotDescription tiago() { return robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"); }

TEST(Raycast, HitsEachShapeAtItsSurface) {
  Scene s;
  s.add({Primitive::Shape::kBox, at(2, 0, 0, 0), {0.5, 0.5, 0.5}, 0});
  s.add({Primitive::Shape::kCylinder, at(0, 3, 0, 0), {0.2, 0.2, 1.0}, 0});
  s.add({Primitive::Shape::kSphere, at(0, -4, 0, 0), {0.3, 0.3, 0.3}, 0});
  s.build();
  auto box = s.cast({0, 0, 0}, {1, 0, 0}, 10);
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->distance, 1.5, 1e-12);
  EXPECT_TRUE(box->normal.isApprox(Eigen::Vector3d(-1, 0, 0)));
  auto cyl = s.cast({0, 0, 0}, {0, 1, 0}, 10);
  ASSERT_TRUE(cyl);
  EXPECT_NEAR(cyl->distance, 2.8, 1e-12);
  auto sph = s.cast({0, 0, 0}, {0, -1, 0}, 10);
  ASSERT_TRUE(sph);
  EXPECT_NEAR(sph->distance, 3.7, 1e-12);
  EXPECT_FALSE(s.cast({0, 0, 0}, {-1, 0, 0}, 10)) << "nothing behind";
  EXPECT_FALSE(s.cast({0, 0, 0}, {1, 0, 0}, 1.0)) << "beyond the range";
}

TEST(Raycast, RotatedBoxAndTopOfCylinder) {
  Scene s;
  s.add({Primitive::Shape::kBox, at(2, 0, 0, M_PI / 4), {0.5, 0.5, 0.5}, 0});
  s.add({Primitive::Shape::kCylinder, at(0, 0, -2, 0), {0.2, 0.2, 0.5}, 0});
  s.build();
  auto box = s.cast({0, 0, 0}, {1, 0, 0}, 10);
  ASSERT_TRUE(box);
  EXPECT_NEAR(box->distance, 2 - 0.5 * std::sqrt(2.0), 1e-9) << "a corner faces the ray";
  auto top = s.cast({0, 0, 0}, {0, 0, -1}, 10);
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->distance, 1.5, 1e-12);
  EXPECT_TRUE(top->normal.isApprox(Eigen::Vector3d(0, 0, 1)));
}

TEST(Raycast, ManyPrimitivesGiveTheSameAnswerAsBruteForce) {
  Scene s;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-5, 5), size(0.05, 0.4), ang(-M_PI, M_PI);
  for (int i = 0; i < 200; ++i)
    s.add({static_cast<Primitive::Shape>(i % 3), at(pos(rng), pos(rng), pos(rng) / 5, ang(rng)),
           {size(rng), size(rng), size(rng)}, 0});
  s.build();
  for (int k = 0; k < 500; ++k) {
    const double a = ang(rng);
    const Eigen::Vector3d dir(std::cos(a), std::sin(a), 0.1 * std::sin(3 * a));
    const Eigen::Vector3d d = dir.normalized();
    auto fast = s.cast({0, 0, 0}, d, 20);
    double brute = 20;
    for (const auto& p : s.primitives())
      if (auto h = p.intersect({0, 0, 0}, d, brute)) {
        brute = h->first;
      }
    ASSERT_EQ(fast.has_value(), brute < 20) << k;
    if (fast) {
      EXPECT_NEAR(fast->distance, brute, 1e-12) << k;
    }
  }
}

TEST(Raycast, ARayInABundleHitsWhatItHitsThroughTheHierarchy) {
  Scene s;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-5, 5), size(0.05, 0.4), ang(-M_PI, M_PI), unit(0, 1);
  for (int i = 0; i < 200; ++i)
    s.add({static_cast<Primitive::Shape>(i % 3), at(pos(rng), pos(rng), pos(rng) / 5, ang(rng)),
           {size(rng), size(rng), size(rng)}, 0});
  s.build();
  const auto eye = s.eye({0.3, -0.2, 0.1});
  std::size_t largest = 0;
  for (int k = 0; k < 50; ++k) {
    // A narrow cone round a random axis, as a camera tile's.
    const double a = ang(rng), e = 0.3 * (unit(rng) - 0.5), w = 0.05 + 0.2 * unit(rng);
    auto direction = [](double yaw, double pitch) {
      return Eigen::Vector3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
    };
    const std::array<Eigen::Vector3d, 4> corners{direction(a - w, e - w), direction(a + w, e - w),
                                                 direction(a + w, e + w), direction(a - w, e + w)};
    const auto bundle = s.bundle(eye, corners, 8);
    largest = std::max(largest, bundle.primitives.size());
    ASSERT_TRUE(std::is_sorted(bundle.near.begin(), bundle.near.end()));
    int last = -1;
    for (int r = 0; r < 40; ++r) {
      // Any direction inside the cone: a positive blend of its corners.
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      for (const auto& c : corners) d += unit(rng) * c;
      d.normalize();
      const auto through_tree = s.cast(eye, d, 8);
      const auto through_bundle = s.cast(eye, bundle, d, 8, -1, last);
      last = through_bundle ? through_bundle->primitive : -1;
      ASSERT_EQ(through_tree.has_value(), through_bundle.has_value()) << k << " " << r;
      if (through_tree) {
        EXPECT_NEAR(through_tree->distance, through_bundle->distance, 1e-12) << k << " " << r;
        EXPECT_NEAR((through_tree->normal - through_bundle->normal).norm(), 0, 1e-9) << k << " " << r;
      }
    }
  }
  EXPECT_LT(largest, s.size() / 4) << "a narrow cone should hold few of the primitives";
}

TEST(World, KitchenHasItsFixturesJarsAndChairs) {
  const World w = kitchen();
  EXPECT_EQ(w.jars.size(), 3u);
  EXPECT_EQ(w.boxes.size(), 3u);
  EXPECT_NEAR(w.fixture("table_top").pose.translation().z() + w.fixture("table_top").size.z() / 2, 0.74, 1e-9);
  int chair_parts = 0;
  for (const auto& f : w.fixtures) chair_parts += f.name.rfind("chair_", 0) == 0 ? 1 : 0;
  EXPECT_EQ(chair_parts, 6 * 6) << "six chairs of seat, four legs and a back";
  EXPECT_EQ(w.placement_surface, "table_top");
}

TEST(World, SchemaErrorsNameFileAndKey) {
  auto err = [](const std::string& yaml) -> std::string {
    try {
      parse_world(yaml, "k.yaml");
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(err("fixtures: [{name: a, size: [1, 1], position: [0, 0, 0]}]").find("fixtures[0].size"),
            std::string::npos);
  EXPECT_NE(err("jars: [{name: j, position: [0, 0, 0], mass: -1}]").find("jars[0].mass"), std::string::npos);
  EXPECT_NE(err("placement_surface: moon").find("placement_surface"), std::string::npos);
  EXPECT_NE(err("chairs: {places: [{name: c, x: 0, y: 0, colour: red}]}").find("chairs.places[0].colour"),
            std::string::npos);
  EXPECT_NE(err("walls: []").find("unknown key"), std::string::npos);
}

TEST(Lidar, ScanAtTheStartMatchesTheKnownWalls) {
  const World w = kitchen();
  auto ws = make_world_scene(w);
  auto spec = tiago().lidar;
  spec.noise_sigma = spec.dropout = 0;  // exact
  // The lidar of a robot at the start pose (0, 0, yaw 0): 0.202 m ahead of
  // the base centre, 0.0945 m above the floor.
  const auto pose = at(0.202, 0, 0.0945, 0);
  std::mt19937 rng(1);
  const auto r = scan_lidar(ws.scene, spec, pose, rng);
  ASSERT_EQ(r.size(), 667u);
  auto beam = [&](double angle) {
    const double step = spec.field_of_view / (spec.beams - 1);
    return r[static_cast<std::size_t>(std::lround((angle + spec.field_of_view / 2) / step))];
  };
  // Straight ahead: the counter's plinth, front face at x = 1.45.
  EXPECT_NEAR(beam(0.0), 1.45 - 0.202, 0.01);
  // Left (+y): the north counter's cabinet front at y = 1.06.
  EXPECT_NEAR(beam(M_PI / 2), 1.36 - 0.30, 0.01);
  // Right (-y): at x = 0.202 the ray passes east of the table and chairs
  // and west of the inner wall (x 1.25) to the south wall at y = -3.92.
  EXPECT_NEAR(beam(-M_PI / 2), 3.92, 0.01);
  // Every beam has a return inside the closed room.
  for (float x : r) EXPECT_TRUE(std::isfinite(x));
}

TEST(Lidar, NoiseIsSeededAndSmall) {
  auto ws = make_world_scene(kitchen());
  auto spec = tiago().lidar;
  ASSERT_EQ(spec.noise_sigma, 0.01) << "the robot file's figure";
  const double dropout = spec.dropout;
  ASSERT_GT(dropout, 0.0);
  const auto pose = at(0.202, 0, 0.0945, 0);
  spec.noise_sigma = spec.dropout = 0;
  std::mt19937 clean_rng(1);
  const auto clean = scan_lidar(ws.scene, spec, pose, clean_rng);
  spec.noise_sigma = 0.01;
  std::mt19937 a(42), b(42);
  const auto n1 = scan_lidar(ws.scene, spec, pose, a);
  const auto n2 = scan_lidar(ws.scene, spec, pose, b);
  EXPECT_EQ(n1, n2) << "same seed, same scan";
  double sum2 = 0;
  for (std::size_t i = 0; i < clean.size(); ++i) sum2 += (n1[i] - clean[i]) * (n1[i] - clean[i]);
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(clean.size())), 0.01, 0.002);
  // Dropouts: about that share of the beams, over 30 scans, read nothing.
  spec.dropout = dropout;
  std::size_t lost = 0, beams = 0;
  for (int k = 0; k < 30; ++k)
    for (float x : scan_lidar(ws.scene, spec, pose, a)) {
      lost += std::isinf(x) ? 1 : 0;
      ++beams;
    }
  EXPECT_NEAR(static_cast<double>(lost) / static_cast<double>(beams), dropout, 0.004);
}

TEST(Camera, JarShowsItsColourAtTheExpectedPixel) {
  const World w = kitchen();
  auto ws = make_world_scene(w);
  auto spec = tiago().camera;
  const auto& jar = w.jars[0];  // honey, amber
  // A camera 1 m in front of the jar at its mid height, looking at it.
  const Eigen::Vector3d target = jar.base + Eigen::Vector3d(0, 0, jar.height / 2);
  const auto cam = at(target.x() - 1.0, target.y(), target.z(), 0);
  const auto img = render_rgbd(ws, spec, cam);
  const int cu = spec.width / 2, cv = spec.height / 2;
  const std::size_t idx = static_cast<std::size_t>(cv * spec.width + cu);
  const double r = img.rgb[3 * idx], g = img.rgb[3 * idx + 1], b = img.rgb[3 * idx + 2];
  // Amber: red > green > blue, in the jar's proportions up to shading.
  EXPECT_GT(r, g);
  EXPECT_GT(g, b);
  EXPECT_NEAR(g / r, jar.colour.g / jar.colour.r, 0.03);
  EXPECT_NEAR(img.depth[idx], 1.0 - jar.radius, 0.005);
}

}  // namespace
}  // namespace tiago::sim
