#include "simulator/object_physics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tiago::sim {
namespace {

World kitchen() { return load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"); }

/// A pose at (x, y, z), upright.
Eigen::Isometry3d at(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(x, y, z));
  return T;
}

double tilt_deg(const Eigen::Isometry3d& T) {
  return std::acos(std::clamp(T.linear().col(2).z(), -1.0, 1.0)) * 180 / M_PI;
}

TEST(ObjectPhysics, JarsLeftOnTheCounterStayPut) {
  const World w = kitchen();
  ObjectPhysicsOptions awake;
  awake.sleep = false;  // the contact itself must hold them, not sleeping
  ObjectPhysics physics(w, awake);
  ASSERT_EQ(physics.names().size(), 6u) << "three jars and three cereal boxes";
  physics.advance(1.0);  // settle into the contact
  std::vector<Eigen::Vector3d> settled;
  for (std::size_t i = 0; i < 6; ++i) settled.push_back(physics.pose(i).translation());
  physics.advance(60.0);
  for (std::size_t i = 0; i < 6; ++i) {
    const Eigen::Vector3d p = physics.pose(i).translation();
    EXPECT_LT((p - settled[i]).norm(), 0.001) << physics.names()[i] << " crept";
    EXPECT_NEAR(p.z(), 0.889, 0.003) << physics.names()[i] << " rests on the worktop at z = 0.89";
    EXPECT_LT(tilt_deg(physics.pose(i)), 0.5);
  }
}

TEST(ObjectPhysics, ARunStartsWithTheObjectsAtRestWhereTheWorldFilePutsThem) {
  const World w = kitchen();
  ObjectPhysics physics(w);
  EXPECT_TRUE(physics.asleep()) << "settled before time 0";
  EXPECT_EQ(physics.time(), 0.0);
  for (std::size_t i = 0; i < w.jars.size(); ++i) {
    EXPECT_LT(physics.speed(i), 1e-4) << w.jars[i].name;
    EXPECT_LT((physics.pose(i).translation() - w.jars[i].base).norm(), 0.001) << w.jars[i].name;
  }
  ObjectPhysicsOptions unsettled;
  unsettled.settle_max = 0;
  EXPECT_FALSE(ObjectPhysics(w, unsettled).asleep()) << "without settling, the contacts have yet to take the weight";
}

TEST(ObjectPhysics, DroppedJarFallsOntoTheTableAndStandsUpright) {
  const World w = kitchen();
  ObjectPhysics physics(w);
  Eigen::Isometry3d above = at(-0.65, -1.43, 0.74 + 0.02);
  physics.place(0, above);
  physics.advance(2.0);
  const Eigen::Isometry3d T = physics.pose(0);
  EXPECT_NEAR(T.translation().z(), 0.74, 0.003) << "lands on the table top";
  EXPECT_NEAR(T.translation().x(), -0.65, 0.005);
  EXPECT_LT(tilt_deg(T), 1.0);
  EXPECT_LT(physics.speed(0), 1e-3);
}

TEST(ObjectPhysics, JarPushedOffTheCounterEdgeFallsToTheFloor) {
  const World w = kitchen();
  ObjectPhysics physics(w);
  // Half over the counter's front edge (x = 1.44): it tips and falls.
  Eigen::Isometry3d edge = at(1.44 - 0.02, 0.2, 0.89 + 0.001);
  physics.place(0, edge);
  physics.advance(3.0);
  EXPECT_LT(physics.pose(0).translation().z(), 0.2) << "it fell";
}

TEST(ObjectPhysics, RestingObjectsSleepAndPlacingWakesThem) {
  const World w = kitchen();
  ObjectPhysics physics(w);
  physics.advance(2.0);
  EXPECT_TRUE(physics.asleep()) << "three jars at rest on the counter";
  const Eigen::Isometry3d before = physics.pose(2);
  Eigen::Isometry3d drop = at(-0.9, -2.0, 0.80);
  physics.place(2, drop);
  EXPECT_FALSE(physics.asleep());
  physics.advance(1.0);
  EXPECT_NEAR(physics.pose(2).translation().z(), 0.74, 0.003) << "fell onto the table while awake";
  EXPECT_GT((physics.pose(2).translation() - before.translation()).norm(), 1.0);
  EXPECT_NEAR(physics.time(), 3.0, 1e-9) << "time goes on while asleep";
}

TEST(ObjectPhysics, ARobotSphereSweptThroughAJarPushesItAndOneThatStopsShortDoesNot) {
  const World w = kitchen();
  ObjectPhysics physics(w);
  ASSERT_TRUE(physics.asleep());
  const Eigen::Vector3d jar = physics.pose(0).translation();
  const double r = w.jars[0].radius;
  // A 3 cm sphere at the jar's mid-height, coming in along +y.
  auto sweep = [&](double from_y, double to_y) {
    for (int i = 0; i <= 100; ++i) {
      const double y = from_y + (to_y - from_y) * i / 100.0;
      physics.set_pushers({{jar + Eigen::Vector3d(0, y, 0.06), 0.03}});
      physics.advance(0.01);
    }
  };
  sweep(-0.2, -(r + 0.031));  // stops a millimetre short of the jar
  EXPECT_TRUE(physics.asleep()) << "nothing touched it";
  EXPECT_EQ(physics.pose(0).translation(), jar);
  sweep(-(r + 0.031), 0.05);  // on through where the jar stood
  const Eigen::Vector3d moved = physics.pose(0).translation() - jar;
  EXPECT_GT(moved.y(), 0.05) << "pushed along";
  EXPECT_LT(std::abs(moved.x()), 0.02) << "straight ahead";
  // A pusher that overlaps only the skipped (held) object pushes nothing.
  physics.advance(2.0);
  const Eigen::Isometry3d resting = physics.pose(1);
  physics.set_pushers({{resting.translation() + Eigen::Vector3d(0, 0, 0.06), 0.03}}, 1);
  physics.wake();
  physics.advance(0.5);
  EXPECT_LT((physics.pose(1).translation() - resting.translation()).norm(), 1e-4);
}

TEST(ObjectPhysics, AJarDroppedOntoThreeRobotSpheresComesToRestOnThem) {
  const World w = kitchen();
  ObjectPhysics physics(w);
  // Three 2 cm spheres in mid-air, a tripod under a jar 1 cm above them.
  const Eigen::Vector3d centre(0.0, -0.5, 0.5);
  std::vector<Pusher> tripod;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * M_PI * k / 3;
    tripod.push_back({centre + Eigen::Vector3d(0.025 * std::cos(a), 0.025 * std::sin(a), 0), 0.02});
  }
  physics.place(0, at(centre.x(), centre.y(), centre.z() + 0.02 + 0.01));
  double fastest_late = 0;
  for (int i = 0; i < 300; ++i) {
    physics.set_pushers(tripod);
    physics.advance(0.01);
    if (i >= 200) fastest_late = std::max(fastest_late, physics.speed(0));
  }
  EXPECT_LT(fastest_late, 1e-3) << "the contact takes the energy out: it rests";
  EXPECT_NEAR(physics.pose(0).translation().z(), centre.z() + 0.02, 0.003) << "on top of the spheres";
  EXPECT_LT(tilt_deg(physics.pose(0)), 1.0);
}

TEST(ObjectPhysics, ABoxStandingHalfOverTheEdgeTipsOff) {
  const World w = kitchen();
  ObjectPhysics physics(w);
  // Cereal box 1 with more than half its depth beyond the front edge.
  Eigen::Isometry3d edge = at(1.44 - 0.005, 0.2, 0.889 + 0.001);
  physics.place(3, edge);
  physics.advance(3.0);
  EXPECT_LT(physics.pose(3).translation().z(), 0.3) << "it fell off the counter";
}

TEST(ObjectPhysics, RunsRepeatBitwise) {
  const World w = kitchen();
  ObjectPhysics a(w), b(w);
  Eigen::Isometry3d drop = at(-0.5, -1.2, 0.9);
  drop.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  a.place(1, drop);
  b.place(1, drop);
  a.advance(1.5);
  b.advance(1.5);
  EXPECT_TRUE(a.pose(1).matrix() == b.pose(1).matrix());
}

}  // namespace
}  // namespace tiago::sim
