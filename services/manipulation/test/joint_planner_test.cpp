// RRT-Connect in joint space round what a straight move would hit.
#include "services/manipulation/joint_planner.hpp"

#include <gtest/gtest.h>

namespace tiago::manipulation {
namespace {

struct Problem {
  Problem() : kinematics(robot::load_robot(robot::default_robot_file())), model(kinematics) {
    a = kinematics.with_pose("tucked", kinematics.neutral());
    b = kinematics.with_pose("reach_side", kinematics.neutral());
    // A post where the gripper passes halfway along the straight move.
    const Eigen::Vector3d mid =
        kinematics.base_link_in_world(0, 0, 0) * kinematics.pose("grasp_frame", (a + b) / 2).translation();
    places::Surface s;
    s.name = "post";
    s.role = "placement";
    s.min = {mid.x() - 0.04, mid.y() - 0.04};
    s.max = {mid.x() + 0.04, mid.y() + 0.04};
    s.height = 2.0;
    places::Places p;
    p.surfaces.push_back(s);
    scene = ArmScene(p, {}, {}, {});
  }
  robot::Kinematics kinematics;
  ArmModel model;
  ArmScene scene;
  Eigen::VectorXd a, b;
};

TEST(JointPlanner, GoesRoundAPostThatTheStraightMoveHitsAndThePathIsFree) {
  Problem pb;
  const ArmChecker checker(pb.model, pb.scene, {});
  ASSERT_FALSE(checker.check_motion(pb.a, pb.b).free);
  const auto path = plan_joint_path(checker, pb.a, pb.b);
  ASSERT_EQ(path.error, JointPlanError::kOk) << path.message;
  ASSERT_GE(path.waypoints.size(), 2u) << "a straight move would collide";
  EXPECT_LT((path.waypoints.back() - pb.b).norm(), 1e-9);
  // Densely, every leg.
  Eigen::VectorXd prev = pb.a;
  for (const auto& q : path.waypoints) {
    const auto m = checker.check_motion(prev, q, 0.002);
    EXPECT_TRUE(m.free) << describe(*m.collision);
    prev = q;
  }
  EXPECT_GE(path.length, (pb.b - pb.a).norm());
  std::cout << path.waypoints.size() << " waypoints, " << path.length << " rad, " << path.seconds << " s\n";
}

TEST(JointPlanner, TheSameRequestGivesTheSamePath) {
  Problem pb;
  const ArmChecker checker(pb.model, pb.scene, {});
  const auto first = plan_joint_path(checker, pb.a, pb.b);
  const auto second = plan_joint_path(checker, pb.a, pb.b);
  ASSERT_EQ(first.error, JointPlanError::kOk) << first.message;
  ASSERT_EQ(first.waypoints.size(), second.waypoints.size());
  for (std::size_t i = 0; i < first.waypoints.size(); ++i)
    EXPECT_EQ(first.waypoints[i], second.waypoints[i]) << i;
  JointPlannerConfig other;
  other.seed = 7;
  EXPECT_EQ(plan_joint_path(checker, pb.a, pb.b, other).error, JointPlanError::kOk);
}

// Whether there is a path is decided by RRT-Connect's iterations, not by
// the wall time, so that a loaded machine plans what an idle one plans: a
// budget too small for the way round the post fails, and says so, however
// slowly or fast it is spent.
TEST(JointPlanner, TheIterationBudgetDecidesWhetherThereIsAPath) {
  Problem pb;
  const ArmChecker checker(pb.model, pb.scene, {});
  JointPlannerConfig tight;
  tight.max_iterations = 1;
  const auto none = plan_joint_path(checker, pb.a, pb.b, tight);
  EXPECT_EQ(none.error, JointPlanError::kNoPath);
  EXPECT_EQ(none.message, "RRT-Connect found no path in 1 iterations");
  tight.time_limit_s = 60;
  EXPECT_EQ(plan_joint_path(checker, pb.a, pb.b, tight).error, JointPlanError::kNoPath) << "more time is no more budget";
  EXPECT_EQ(plan_joint_path(checker, pb.a, pb.b).error, JointPlanError::kOk);
}

TEST(JointPlanner, AFreeStraightMoveIsOneWaypointAndAGoalInCollisionIsSaidSo) {
  Problem pb;
  const ArmScene nothing;
  const ArmChecker free(pb.model, nothing, {});
  const auto path = plan_joint_path(free, pb.a, pb.b);
  ASSERT_EQ(path.error, JointPlanError::kOk);
  EXPECT_EQ(path.waypoints.size(), 1u);
  // The base moved so that the stretched arm ends in the post.
  const Eigen::Vector3d g = pb.kinematics.base_link_in_world(0, 0, 0) * pb.kinematics.pose("grasp_frame", pb.b).translation();
  const Eigen::Vector3d mid =
      pb.kinematics.base_link_in_world(0, 0, 0) * pb.kinematics.pose("grasp_frame", (pb.a + pb.b) / 2).translation();
  const ArmChecker shifted(pb.model, pb.scene, {mid.x() - g.x(), mid.y() - g.y(), 0});
  const auto blocked = plan_joint_path(shifted, pb.a, pb.b);
  EXPECT_EQ(blocked.error, JointPlanError::kGoalInCollision) << blocked.message;
  EXPECT_NE(blocked.message.find("post"), std::string::npos) << blocked.message;
}

}  // namespace
}  // namespace tiago::manipulation
