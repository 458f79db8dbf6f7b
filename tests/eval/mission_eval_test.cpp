// The mission's judge on hand-placed jars.
#include "tests/eval/mission_eval.hpp"

#include <gtest/gtest.h>

namespace tiago::eval {
namespace {

const auto kKitchen = sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");

ObjectPose at(const std::string& name, double x, double y, double z, double tilt = 0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(Eigen::Vector3d(x, y, z));
  T.rotate(Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()));
  return {name, T};
}

TEST(MissionJudge, ThreeJarsUprightAndApartOnTheTableSucceed) {
  const double top = 0.74;  // the table's top (world file: 0.72 + 0.02)
  const auto v = judge(kKitchen, {at("honey_jar", -0.65, -1.0, top), at("jam_jar_1", -0.65, -1.4, top),
                                  at("jam_jar_2", -0.65, -1.8, top)});
  EXPECT_TRUE(v.success);
  EXPECT_EQ(v.placed, 3);
}

TEST(MissionJudge, AJarOnTheCounterTippedOrTouchingAnotherIsNotPlaced) {
  const double top = 0.74;
  const auto start = judge(kKitchen, {at("honey_jar", 1.714, 0.704, 0.889), at("jam_jar_1", 1.712, -0.302, 0.889),
                                      at("jam_jar_2", 1.926, 0.494, 0.889)});
  EXPECT_EQ(start.placed, 0) << "where they start";
  const auto v = judge(kKitchen, {at("honey_jar", -0.65, -1.0, top, 0.3), at("jam_jar_1", -0.65, -1.4, top),
                                  at("jam_jar_2", -0.65, -1.47, top)});
  EXPECT_FALSE(v.jars[0].upright) << "17 degrees";
  EXPECT_FALSE(v.jars[1].apart);
  EXPECT_FALSE(v.jars[2].apart) << "7 cm apart: touching";
  EXPECT_EQ(v.placed, 0);
  EXPECT_FALSE(v.success);
  EXPECT_THROW(judge(kKitchen, {at("honey_jar", 0, 0, 0)}), std::invalid_argument);
}

}  // namespace
}  // namespace tiago::eval

namespace tiago::eval {
namespace {

TEST(LowerBound, TheSlowestJointAtItsSpeedLimitSetsTheLeastTime) {
  const auto robot = robot::load_robot(robot::default_robot_file());
  const auto& arm1 = robot.joint("arm_1_joint");
  const auto& torso = robot.joint("torso_lift_joint");
  const std::vector<std::string> names{"arm_1_joint", "torso_lift_joint", "no_such_joint"};
  // The arm joint moves 0.5 rad, the torso 0.1 m, the unknown one is left out.
  const double t = least_joint_motion_time(robot, names, {0.0, 0.1, 0.0}, {0.5, 0.2, 100.0});
  EXPECT_DOUBLE_EQ(t, std::max(0.5 / arm1.velocity, 0.1 / torso.velocity));
  EXPECT_DOUBLE_EQ(least_joint_motion_time(robot, names, {0.5, 0.2, 0}, {0.0, 0.1, 0}), t) << "either way";
  EXPECT_DOUBLE_EQ(least_joint_motion_time(robot, names, {0.3, 0.2, 0}, {0.3, 0.2, 0}), 0.0) << "standing still";
}

}  // namespace
}  // namespace tiago::eval
