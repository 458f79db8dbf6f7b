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

namespace tiago::eval {
namespace {

const std::vector<ObjectPose> kStart{at("honey_jar", 1.714, 0.704, 0.889), at("jam_jar_1", 1.712, -0.302, 0.889),
                                     at("jam_jar_2", 1.926, 0.494, 0.889), at("cereal_box_1", 2.025, 0.334, 0.889)};
const std::vector<ObjectPose> kPlaced{at("honey_jar", -0.65, -1.0, 0.74), at("jam_jar_1", -0.65, -1.4, 0.74),
                                      at("jam_jar_2", -0.65, -1.8, 0.74), at("cereal_box_1", 2.025, 0.334, 0.889)};

std::vector<std::string> reasons(const std::vector<Failure>& f) {
  std::vector<std::string> out;
  for (const auto& x : f) out.push_back(x.reason);
  return out;
}

/// A run in ground-truth samples: each jar carried from the counter to the
/// table in turn, then `last` (the objects where they ended).
MotionWatch carried_run(const std::vector<ObjectPose>& last) {
  MotionWatch w;
  w.add(kStart, "");
  auto now = kStart;
  for (std::size_t j = 0; j < 3; ++j) {
    now[j] = at(now[j].name, 0.5, 0.0, 1.0);  // in the gripper, on the way
    w.add(now, now[j].name);
    now[j] = kPlaced[j];
    w.add(now, "");  // let go on the table
  }
  w.add(last, "");
  return w;
}

TEST(MotionWatch, JarsCarriedToTheTableAreNotMovedObjects) {
  const auto w = carried_run(kPlaced);
  EXPECT_TRUE(w.moved().empty());
  EXPECT_TRUE(w.carried("jam_jar_2"));
  EXPECT_FALSE(w.carried("cereal_box_1"));
  const auto why = failures(judge(kKitchen, kPlaced), kKitchen, 0, {}, w.moved(), false, 0);
  EXPECT_TRUE(why.empty()) << why[0].detail;
}

TEST(MotionWatch, AShovedBoxFailsTheRunWithHowFarItMoved) {
  auto shoved = kPlaced;
  shoved[3] = at("cereal_box_1", 2.025, 0.37, 0.889);  // 3.6 cm along the worktop
  const auto w = carried_run(shoved);
  ASSERT_EQ(w.moved().size(), 1u);
  EXPECT_EQ(w.moved()[0].name, "cereal_box_1");
  EXPECT_NEAR(w.moved()[0].moved_m, 0.036, 1e-9);
  const auto why = failures(judge(kKitchen, shoved), kKitchen, 0, {}, w.moved(), false, 0);
  EXPECT_EQ(reasons(why), std::vector<std::string>{"object_moved"});
  EXPECT_NE(why[0].detail.find("cereal_box_1 moved 0.036 m"), std::string::npos) << why[0].detail;
  // Tipped where it stands, or nudged under 2 cm, are told apart.
  auto tipped = kPlaced;
  tipped[3] = at("cereal_box_1", 2.025, 0.334, 0.889, 0.3);
  EXPECT_EQ(carried_run(tipped).moved().size(), 1u) << "17 degrees";
  auto nudged = kPlaced;
  nudged[3] = at("cereal_box_1", 2.025, 0.344, 0.889);
  EXPECT_TRUE(carried_run(nudged).moved().empty()) << "1 cm";
}

TEST(MotionWatch, AJarKnockedOnTheCounterBeforeItIsGraspedHasMoved) {
  MotionWatch w;
  w.add(kStart, "");
  auto knocked = kStart;
  knocked[1] = at("jam_jar_1", 1.712, -0.25, 0.889, 0.2);
  w.add(knocked, "");
  ASSERT_EQ(w.moved().size(), 1u);
  EXPECT_EQ(w.moved()[0].name, "jam_jar_1");
}

TEST(Failures, AnArmTouchingTheCounterFailsTheRunAndNamesThePart) {
  const auto w = carried_run(kPlaced);
  const std::vector<ContactRecord> reported{{41.5, "arm_4_link", "counter_top", {1.5, 0.2, 0.88}}};
  const auto why = failures(judge(kKitchen, kPlaced), kKitchen, 1, reported, w.moved(), false, 0);
  EXPECT_EQ(reasons(why), std::vector<std::string>{"contact"});
  EXPECT_NE(why[0].detail.find("arm_4_link touched counter_top at t = 41.5 s"), std::string::npos) << why[0].detail;
  // The count is the simulator's even when a detail was lost.
  EXPECT_EQ(reasons(failures(judge(kKitchen, kPlaced), kKitchen, 2, {}, {}, false, 0)),
            std::vector<std::string>{"contact"});
}

// Level 3 pushes a chair across the floor: a chair that runs into the
// robot while it stands still is told apart from the robot driving into it.
TEST(Failures, APushedChairThatStrikesTheRobotStandingStillIsToldApart) {
  auto pushed = kKitchen;
  // 0.68 + 0.87 m at 0.8 m/s: pushed from t = 20.0 to 21.94 s.
  pushed.motions.push_back({"chair_3", 20.0, 0.8, {{-0.18, -1.87}, {0.5, -1.87}, {0.5, -1.0}}});
  EXPECT_EQ(pushing(pushed, "chair_3_seat", 21.0), &pushed.motions[0]);
  EXPECT_EQ(pushing(pushed, "chair_3_leg_2", 22.3), &pushed.motions[0]) << "just after: it was still coming";
  EXPECT_EQ(pushing(pushed, "chair_3_seat", 19.9), nullptr) << "not yet pushed";
  EXPECT_EQ(pushing(pushed, "chair_3_seat", 23.0), nullptr) << "long stopped";
  EXPECT_EQ(pushing(pushed, "chair_2_seat", 21.0), nullptr) << "another chair";

  const auto w = carried_run(kPlaced);
  std::vector<ContactRecord> reported{{21.5, "base", "chair_3_leg_2", {0.5, -1.3, 0.05}, true}};
  auto why = failures(judge(pushed, kPlaced), pushed, 1, reported, w.moved(), false, 0);
  EXPECT_EQ(reasons(why), std::vector<std::string>{"struck_while_still"});
  EXPECT_NE(why[0].detail.find("base was struck by chair_3_leg_2 at t = 21.5 s"), std::string::npos) << why[0].detail;
  reported[0].robot_still = false;  // the robot drove into it
  EXPECT_EQ(reasons(failures(judge(pushed, kPlaced), pushed, 1, reported, w.moved(), false, 0)),
            std::vector<std::string>{"contact"});
  reported[0].robot_still = true;
  reported[0].other = "chair_2_seat";  // standing where it stood
  EXPECT_EQ(reasons(failures(judge(pushed, kPlaced), pushed, 1, reported, w.moved(), false, 0)),
            std::vector<std::string>{"contact"});
}

TEST(StillWatch, TheRobotStandsStillOnlyWhenNeitherItsBaseNorAJointMoved) {
  StillWatch s;
  for (int i = 0; i <= 20; ++i) {
    const double t = 0.1 * i;
    s.add_base(t, {i < 10 ? 0.02 * i : 0.2, 0, 0});  // drives 0.2 m, stops at t = 1.0 s
    s.add_joints(t, {0.0, t < 1.6 ? 0.0 : 0.2});     // a joint moves at t = 1.6 s
  }
  EXPECT_FALSE(s.still(0.9)) << "driving";
  EXPECT_FALSE(s.still(1.2)) << "stopped 0.2 s ago: the window saw it move";
  EXPECT_TRUE(s.still(1.55));
  EXPECT_FALSE(s.still(1.8)) << "the arm moved";
  EXPECT_FALSE(StillWatch{}.still(1.0)) << "nothing seen";
  EXPECT_FALSE(s.still(0.2)) << "no sample before the window";
}

TEST(Failures, AJarDroppedOnTheFloorIsNotPlacedAndSaysWhere) {
  auto dropped = kPlaced;
  dropped[0] = at("honey_jar", 0.3, -0.9, 0.0, 1.5);
  const auto why = failures(judge(kKitchen, dropped), kKitchen, 0, {}, {}, false, 0);
  EXPECT_EQ(reasons(why), std::vector<std::string>{"jar_not_placed"});
  EXPECT_NE(why[0].detail.find("honey_jar not on table_top: on the floor"), std::string::npos) << why[0].detail;
  const auto late = failures(judge(kKitchen, kStart), kKitchen, 0, {}, {}, true, 240);
  EXPECT_EQ(reasons(late), (std::vector<std::string>{"jar_not_placed", "jar_not_placed", "jar_not_placed",
                                                     "time_limit"}));
  EXPECT_NE(late[0].detail.find("on counter_top"), std::string::npos) << late[0].detail;
}

TEST(LowerBound, BeforeTheRunItIsBelowWhatTheStockMissionTakesAndGrowsWithDistance) {
  const auto robot = robot::load_robot(robot::default_robot_file());
  const double reach = horizontal_reach(robot);
  EXPECT_GT(reach, 0.9) << "reach_side puts the grasp point 0.97 m out";
  EXPECT_LT(reach, 1.3);
  const double stock = lower_bound_before_run(kKitchen, robot);
  EXPECT_GT(stock, 1.0);
  EXPECT_LT(stock, 38.9) << "the judge's bound on the stock mission's own path";
  auto far = kKitchen;
  far.robot_start = {-1.8, -3.5, 0};
  EXPECT_GT(lower_bound_before_run(far, robot), stock + 3.0) << "4.6 m farther from the honey jar";
}

}  // namespace
}  // namespace tiago::eval
