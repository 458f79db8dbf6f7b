#include "services/manipulation/ik.hpp"

#include "common/robot/robot_description.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace tiago::manipulation {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRoundTripPosition = 0.002;            // m
constexpr double kRoundTripOrientation = 2 * kPi / 180;  // rad

double angle_between(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

class TiagoIk : public ::testing::Test {
 protected:
  robot::RobotDescription d = robot::load_robot(robot::default_robot_file());
  robot::Kinematics k{d};
  IkSolver solver{k};
  Eigen::VectorXd drive = k.with_pose("drive", k.neutral());

  /// Forward kinematics of the result reaches the target (2 mm, 2 degrees).
  void expect_round_trip(const IkResult& r, const Eigen::Isometry3d& target, IkGoal goal) const {
    ASSERT_TRUE(r.success) << r.message;
    const Eigen::Isometry3d reached = solver.frame_pose(r.q);
    EXPECT_LT((reached.translation() - target.translation()).norm(), kRoundTripPosition);
    if (goal == IkGoal::kPose) {
      EXPECT_LT(angle_between(reached, target), kRoundTripOrientation);
    }
    EXPECT_TRUE(solver.within_limits(r.q));
  }

  /// The fraction of `n` seeded random reachable targets solved from the
  /// drive pose, each checked by forward kinematics.
  double round_trips(int n, IkGoal goal, std::uint32_t seed) const {
    std::mt19937 rng(seed);
    int solved = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Isometry3d target = solver.frame_pose(solver.random_configuration(rng, drive));
      const IkResult r = solver.solve(target, drive, goal);
      EXPECT_TRUE(solver.within_limits(r.q)) << "target " << i;
      if (!r.success) continue;
      ++solved;
      const Eigen::Isometry3d reached = solver.frame_pose(r.q);
      EXPECT_LT((reached.translation() - target.translation()).norm(), kRoundTripPosition) << "target " << i;
      if (goal == IkGoal::kPose) {
        EXPECT_LT(angle_between(reached, target), kRoundTripOrientation) << "target " << i;
      }
      EXPECT_LE(r.position_error_m, solver.config().position_tolerance_m);
    }
    return static_cast<double>(solved) / n;
  }

  /// A jar's centre on the kitchen counter, `ahead` m in front of base_link:
  /// worktop 0.89 m above the floor, jar centre about 0.06 m above it.
  Eigen::Vector3d jar_on_counter(double ahead, double left = 0) const {
    return {ahead, left, 0.89 + 0.06 - d.base.base_link_height};
  }
};

TEST_F(TiagoIk, FullPoseRoundTripsOnRandomReachablePoses) {
  // bench_ik measures 99.5 % on 10,000 such targets; 300 leave a margin.
  EXPECT_GE(round_trips(300, IkGoal::kPose, 7), 0.98);
}

TEST_F(TiagoIk, PositionOnlyRoundTripsOnRandomReachablePoses) {
  EXPECT_GE(round_trips(200, IkGoal::kPosition, 11), 0.98);
}

TEST_F(TiagoIk, OtherFramesAndJointSubsetsSolve) {
  IkConfig c;
  c.frame = "arm_tool_link";
  c.joints = {"arm_1_joint", "arm_2_joint", "arm_3_joint", "arm_4_joint",
              "arm_5_joint", "arm_6_joint", "arm_7_joint"};  // torso held
  const IkSolver arm_only(k, c);
  std::mt19937 rng(3);
  const Eigen::VectorXd q_true = arm_only.random_configuration(rng, drive);
  const Eigen::Isometry3d target = arm_only.frame_pose(q_true);
  const IkResult r = arm_only.solve(target, drive);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_LT((arm_only.frame_pose(r.q).translation() - target.translation()).norm(), kRoundTripPosition);
  EXPECT_EQ(r.q[k.joint_index("torso_lift_joint")], drive[k.joint_index("torso_lift_joint")]);
}

TEST_F(TiagoIk, JointsOutsideTheChainKeepTheirSeedValues) {
  Eigen::VectorXd seed = drive;
  seed[k.joint_index("head_1_joint")] = 0.4;
  seed[k.joint_index("gripper_left_finger_joint")] = 0.03;
  std::mt19937 rng(5);
  const Eigen::Isometry3d target = solver.frame_pose(solver.random_configuration(rng, seed));
  const IkResult r = solver.solve(target, seed);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.q[k.joint_index("head_1_joint")], 0.4);
  EXPECT_EQ(r.q[k.joint_index("gripper_left_finger_joint")], 0.03);
}

TEST_F(TiagoIk, TheSameRequestGivesTheSameAnswer) {
  std::mt19937 rng(9);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Isometry3d target = solver.frame_pose(solver.random_configuration(rng, drive));
    const IkResult a = solver.solve(target, drive), b = solver.solve(target, drive);
    EXPECT_EQ(a.success, b.success);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.iterations, b.iterations);
  }
}

TEST_F(TiagoIk, JarGraspTargetsApproachHorizontallyWithTheFingersClosingHorizontally) {
  const Eigen::Vector3d jar = jar_on_counter(0.65, 0.1);
  const GraspTargets t = jar_grasp(jar);
  EXPECT_TRUE(t.grasp.translation().isApprox(jar));
  EXPECT_NEAR(t.approach.z(), 0.0, 1e-12);
  EXPECT_NEAR(t.approach.norm(), 1.0, 1e-12);
  EXPECT_TRUE(t.approach.head<2>().normalized().isApprox(jar.head<2>().normalized()))
      << "from base_link towards the jar";
  EXPECT_TRUE(t.grasp.linear().col(0).isApprox(t.approach)) << "x: out of the wrist, along the approach";
  EXPECT_NEAR(t.grasp.linear().col(1).z(), 0.0, 1e-12) << "y: the fingers' axis, horizontal";
  EXPECT_TRUE(t.grasp.linear().col(2).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(t.grasp.linear().determinant(), 1.0, 1e-12);
  EXPECT_TRUE(t.pre_grasp.linear().isApprox(t.grasp.linear()));
  EXPECT_TRUE((t.grasp.translation() - t.pre_grasp.translation()).isApprox(JarGraspConfig{}.pre_grasp_distance_m *
                                                                          t.approach));
  EXPECT_THROW(jar_grasp({0.0, 0.005, 0.8}), std::invalid_argument);
  EXPECT_THROW(jar_grasp({NAN, 0.0, 0.8}), std::invalid_argument);
}

TEST_F(TiagoIk, APitchedGraspPointsDownButStillClosesTheFingersHorizontally) {
  const Eigen::Vector3d jar = jar_on_counter(0.65, 0.1);
  JarGraspConfig c;
  c.pitch_rad = 0.25;
  const GraspTargets t = jar_grasp(jar, c);
  const GraspTargets level = jar_grasp(jar);
  EXPECT_TRUE(t.grasp.translation().isApprox(jar));
  EXPECT_NEAR(t.approach.z(), -std::sin(0.25), 1e-12) << "pointing down";
  EXPECT_TRUE(t.approach.head<2>().normalized().isApprox(level.approach.head<2>())) << "from the same side";
  EXPECT_TRUE(t.grasp.linear().col(1).isApprox(level.grasp.linear().col(1))) << "the fingers' axis unchanged";
  EXPECT_NEAR(t.grasp.linear().col(2).z(), std::cos(0.25), 1e-12);
  EXPECT_NEAR(t.grasp.linear().determinant(), 1.0, 1e-12);
  EXPECT_NEAR(t.pre_grasp.translation().z() - jar.z(), c.pre_grasp_distance_m * std::sin(0.25), 1e-12)
      << "the pre-grasp pose higher, behind";
  c.pitch_rad = M_PI / 2;
  EXPECT_THROW(jar_grasp(jar, c), std::invalid_argument);
}

TEST_F(TiagoIk, AJarOnTheCounterInFrontOfTheRobotIsReachable) {
  for (const double ahead : {0.6, 0.65, 0.7}) {
    for (const double left : {-0.15, 0.0, 0.15}) {
      SCOPED_TRACE(testing::Message() << "jar " << ahead << " m ahead, " << left << " m left");
      const GraspTargets t = jar_grasp(jar_on_counter(ahead, left));
      const IkResult pre = solver.solve(t.pre_grasp, drive);
      expect_round_trip(pre, t.pre_grasp, IkGoal::kPose);
      // The grasp from the pre-grasp, as the service moves.
      const IkResult grasp = solver.solve(t.grasp, pre.q);
      expect_round_trip(grasp, t.grasp, IkGoal::kPose);
      // The fingers (along gripper_link's y) close horizontally.
      const Eigen::Isometry3d gripper = k.pose("gripper_link", grasp.q);
      EXPECT_NEAR(gripper.linear().col(1).z(), 0.0, 0.03);
    }
  }
}

TEST_F(TiagoIk, AFarTargetIsOutOfReachWithAReason) {
  Eigen::Isometry3d target = jar_grasp(jar_on_counter(3.0)).grasp;
  const IkResult r = solver.solve(target, drive);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error, IkError::kOutOfReach);
  EXPECT_NE(r.message.find("reaches at most"), std::string::npos) << r.message;
  EXPECT_GT(r.position_error_m, 1.0);
  EXPECT_TRUE(solver.within_limits(r.q));
  EXPECT_GT(solver.reach_m(), 1.0);
  EXPECT_LT(solver.reach_m(), 2.0);
}

TEST_F(TiagoIk, ATargetWithinTheReachBoundButOutsideTheWorkspaceFailsToConverge) {
  // 1.1 m above the torso's top: inside the (triangle-inequality) reach
  // bound, but the arm's joint limits keep the gripper from pointing up there.
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(0.0, 0.0, 1.9);
  const IkResult r = solver.solve(target, drive, IkGoal::kPosition);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error, IkError::kNoConvergence);
  EXPECT_NE(r.message.find("closest"), std::string::npos) << r.message;
  EXPECT_GT(r.position_error_m, 0.05);
  EXPECT_EQ(r.attempts, solver.config().max_attempts);
  EXPECT_TRUE(solver.within_limits(r.q));
}

TEST_F(TiagoIk, ASpentTimeBudgetIsATimeout) {
  IkConfig c;
  c.timeout_s = 1e-9;  // spent before the first step
  const IkSolver hurried(k, c);
  const IkResult r = hurried.solve(jar_grasp(jar_on_counter(0.65)).grasp, drive);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error, IkError::kTimeout);
  EXPECT_NE(r.message.find("time budget"), std::string::npos) << r.message;
  EXPECT_TRUE(hurried.within_limits(r.q));
}

TEST_F(TiagoIk, AnExhaustedBudgetReportsTheClosestConfiguration) {
  IkConfig c;
  c.max_attempts = 1;
  c.max_iterations = 2;
  const IkSolver hurried(k, c);
  const GraspTargets t = jar_grasp(jar_on_counter(0.65));
  const IkResult r = hurried.solve(t.grasp, drive);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error, IkError::kNoConvergence);
  EXPECT_NE(r.message.find("closest"), std::string::npos) << r.message;
  EXPECT_GT(r.position_error_m, c.position_tolerance_m);
  EXPECT_LE(r.iterations, 2);
  EXPECT_TRUE(hurried.within_limits(r.q));
  const Eigen::Isometry3d reached = hurried.frame_pose(r.q);
  EXPECT_NEAR((reached.translation() - t.grasp.translation()).norm(), r.position_error_m, 1e-12);
}

TEST_F(TiagoIk, JointLimitsAreNeverViolatedEvenForUnreachableTargets) {
  // Targets all over a box round the robot, most of them out of the arm's
  // workspace or orientation range, from seeds at and beyond the limits.
  IkConfig c;
  c.max_attempts = 3;  // the failures spend the whole budget
  const IkSolver s(k, c);
  std::mt19937 rng(13);
  std::uniform_int_distribution<int> coin(0, 1);
  for (int i = 0; i < 200; ++i) {
    Eigen::VectorXd seed = s.random_configuration(rng, drive);
    for (const auto& name : c.joints) {
      const auto& j = d.joint(name);
      if (coin(rng)) seed[k.joint_index(name)] = coin(rng) ? j.upper + 0.5 : j.lower - 0.5;
    }
    Eigen::Isometry3d target = s.frame_pose(s.random_configuration(rng, drive));
    target.translation() += Eigen::Vector3d(coin(rng) * 0.4 - 0.2, coin(rng) * 0.4 - 0.2, coin(rng) * 0.4 - 0.2);
    const IkResult r = s.solve(target, seed);
    EXPECT_TRUE(s.within_limits(r.q, 0.0)) << "target " << i << ": " << r.message;
  }
}

TEST_F(TiagoIk, ThePosturePreferencePullsAPositionOnlySolutionTowardsThePreferredPose) {
  IkConfig with, without;
  with.preferred_pose = "reach_side";
  without.posture_gain = 0;
  const IkSolver preferring(k, with), indifferent(k, without);
  const Eigen::Vector3d jar = jar_on_counter(0.65, -0.2);
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = jar;
  const IkResult a = preferring.solve(target, drive, IkGoal::kPosition);
  const IkResult b = indifferent.solve(target, drive, IkGoal::kPosition);
  ASSERT_TRUE(a.success) << a.message;
  ASSERT_TRUE(b.success) << b.message;
  const auto distance = [&](const Eigen::VectorXd& q) {
    double sum = 0;
    for (const auto& name : with.joints) {
      const int i = k.joint_index(name);
      sum += std::pow(q[i] - preferring.preferred()[i], 2);
    }
    return std::sqrt(sum);
  };
  EXPECT_LT(distance(a.q), distance(b.q));
  EXPECT_NEAR(preferring.preferred()[k.joint_index("arm_1_joint")], 0.6, 1e-12);
}

TEST_F(TiagoIk, BadRequestsAndConfigurationsAreRejected) {
  const IkResult r = solver.solve(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(3));
  EXPECT_EQ(r.error, IkError::kInvalid);
  Eigen::Isometry3d nan_target = Eigen::Isometry3d::Identity();
  nan_target.translation().x() = NAN;
  EXPECT_EQ(solver.solve(nan_target, drive).error, IkError::kInvalid);

  IkConfig c;
  c.frame = "no_such_frame";
  EXPECT_THROW(IkSolver(k, c), std::invalid_argument);
  c = {};
  c.joints.push_back("head_1_joint");  // does not move the grasp frame
  EXPECT_THROW(IkSolver(k, c), std::invalid_argument);
  c = {};
  c.joints = {"arm_tool_joint"};  // fixed
  EXPECT_THROW(IkSolver(k, c), std::invalid_argument);
  c = {};
  c.preferred_pose = "no_such_pose";
  EXPECT_THROW(IkSolver(k, c), std::invalid_argument);
  c = {};
  c.max_iterations = 0;
  EXPECT_THROW(IkSolver(k, c), std::invalid_argument);
  EXPECT_STREQ(to_string(IkError::kOutOfReach), "out of reach");
}

}  // namespace
}  // namespace tiago::manipulation
