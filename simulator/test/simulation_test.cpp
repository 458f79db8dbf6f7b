#include "simulator/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tiago::sim {
namespace {

constexpr double kDt = 0.01;

Simulation kitchen_sim() {
  return Simulation(load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"),
                    robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"));
}

/// Drives the wheels at +-speed until the remaining distance (or angle)
/// equals the braking distance at the acceleration limit, then stops.
void drive(Simulation& sim, double left_sign, double right_sign, double speed,
           const std::function<double()>& remaining, double per_rad) {
  const auto& b = sim.description().base;
  ASSERT_FALSE(sim.command_wheels(left_sign * speed, right_sign * speed));
  for (int i = 0; i < 10000; ++i) {
    const double w = std::abs(sim.base().left_speed());
    const double braking = per_rad * w * w / (2 * b.max_wheel_acceleration);
    if (remaining() <= braking) break;
    sim.step(kDt);
  }
  ASSERT_FALSE(sim.command_wheels(0, 0));
  for (int i = 0; i < 500; ++i) sim.step(kDt);
}

TEST(Simulation, BaseDrivesOneMetreStraight) {
  auto sim = kitchen_sim();
  const double r = sim.description().base.wheel_radius;
  drive(sim, 1, 1, 5.0, [&] { return 1.0 - sim.base_pose().x; }, r);
  EXPECT_NEAR(sim.base_pose().x, 1.0, 0.02);
  EXPECT_NEAR(sim.base_pose().y, 0.0, 1e-9);
  EXPECT_NEAR(sim.base_pose().yaw, 0.0, 1e-9);
  EXPECT_NEAR(sim.base().distance_travelled(), sim.base_pose().x, 1e-9);
  EXPECT_EQ(sim.collisions(), 0u);
}

TEST(Simulation, BaseTurnsNinetyDegreesOnTheSpot) {
  auto sim = kitchen_sim();
  const auto& b = sim.description().base;
  // Turning: yaw rate = 2 r w / track, so braking angle = (2r/track) w^2/(2a).
  drive(sim, -1, 1, 3.0, [&] { return M_PI / 2 - sim.base_pose().yaw; }, 2 * b.wheel_radius / b.wheel_separation);
  EXPECT_NEAR(sim.base_pose().yaw, M_PI / 2, 2 * M_PI / 180);
  EXPECT_NEAR(std::hypot(sim.base_pose().x, sim.base_pose().y), 0.0, 1e-9) << "on the spot";
}

TEST(Simulation, WheelAccelerationAndSpeedAreLimited) {
  auto sim = kitchen_sim();
  const auto& b = sim.description().base;
  // Backwards, where the room is longest (2 m to the west wall).
  ASSERT_FALSE(sim.command_wheels(-100, -100));  // clamped like a motor driver
  sim.step(0.1);
  EXPECT_NEAR(sim.base().left_speed(), -b.max_wheel_acceleration * 0.1, 1e-9);
  for (int i = 0; i < 240; ++i) sim.step(kDt);
  EXPECT_NEAR(sim.base().left_speed(), -b.max_wheel_speed, 1e-9);
  EXPECT_NEAR(sim.base().linear_velocity(), -1.0, 0.001) << "1.0 m/s at 10.15 rad/s";
  EXPECT_EQ(sim.collisions(), 0u);
}

TEST(Simulation, FurnitureStopsTheBase) {
  auto sim = kitchen_sim();
  ASSERT_FALSE(sim.command_wheels(8, 8));
  for (int i = 0; i < 600; ++i) sim.step(kDt);
  // The counter's plinth starts at x = 1.45; the base's radius is 0.265.
  EXPECT_LT(sim.base_pose().x, 1.45 - 0.265 + 1e-9);
  EXPECT_GT(sim.base_pose().x, 1.45 - 0.265 - 0.12);
  EXPECT_EQ(sim.collisions(), 1u) << "pressing on counts one collision";
  EXPECT_EQ(sim.base().left_speed(), 0.0);
}

TEST(Simulation, BadCommandsAreRejectedAndChangeNothing) {
  auto sim = kitchen_sim();
  EXPECT_TRUE(sim.command_wheels(std::nan(""), 1));
  EXPECT_TRUE(sim.command_wheels(1, INFINITY));
  EXPECT_TRUE(sim.command_joints({"arm_9_joint"}, {0.1}, {}));
  EXPECT_TRUE(sim.command_joints({"arm_1_joint"}, {5.0}, {})) << "outside the range";
  EXPECT_TRUE(sim.command_joints({"arm_1_joint", "arm_2_joint"}, {0.5}, {}));
  EXPECT_TRUE(sim.command_joints({"arm_1_joint"}, {0.5}, {-1}));
  EXPECT_TRUE(sim.command_gripper(0.02, 50));
  const auto before = sim.joints().targets();
  // One bad joint spoils the whole command.
  EXPECT_TRUE(sim.command_joints({"arm_1_joint", "arm_2_joint"}, {0.5, std::nan("")}, {}));
  EXPECT_EQ(sim.joints().targets(), before);
  for (int i = 0; i < 100; ++i) sim.step(kDt);
  EXPECT_EQ(sim.base_pose().x, 0.0);
}

TEST(Simulation, JointsMoveAtTheirSpeedLimit) {
  auto sim = kitchen_sim();
  const int i = sim.kinematics().joint_index("torso_lift_joint");
  ASSERT_FALSE(sim.command_joints({"torso_lift_joint"}, {0.35}, {}));
  sim.step(1.0);
  EXPECT_NEAR(sim.joints().positions()[i], 0.07, 1e-9) << "0.07 m/s";
  for (int k = 0; k < 10; ++k) sim.step(1.0);
  EXPECT_NEAR(sim.joints().positions()[i], 0.35, 1e-12);
}

TEST(Simulation, LidarAtStartSeesTheCounterAndTheRobotStaysOutOfItsOwnScan) {
  auto sim = kitchen_sim();
  const auto r = sim.lidar_scan();
  EXPECT_NEAR(r[r.size() / 2], 1.45 - 0.202, 0.01);
  for (float x : r) EXPECT_GT(x, sim.description().lidar.range_min) << "no self-hits on the base body";
}

}  // namespace
}  // namespace tiago::sim
