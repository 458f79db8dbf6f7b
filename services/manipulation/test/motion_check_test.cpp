// The arm's spheres against the height map, at one configuration and along
// a straight joint motion.
#include "services/manipulation/motion_check.hpp"

#include <gtest/gtest.h>

namespace tiago::manipulation {
namespace {

struct Arm {
  Arm() : kinematics(robot::load_robot(robot::default_robot_file())), model(kinematics) {}
  Eigen::VectorXd pose(const std::string& name) const { return kinematics.with_pose(name, kinematics.neutral()); }
  /// grasp_frame in the world with the base at the origin.
  Eigen::Vector3d grasp_point(const Eigen::VectorXd& q) const {
    return kinematics.base_link_in_world(0, 0, 0) * kinematics.pose("grasp_frame", q).translation();
  }
  robot::Kinematics kinematics;
  ArmModel model;
};

/// A scene of one block (a surface) round `centre`, `half` wide, up to `top`.
ArmScene block(const Eigen::Vector2d& centre, double half, double top) {
  places::Places p;
  places::Surface s;
  s.name = "block";
  s.role = "placement";
  s.min = {centre.x() - half, centre.y() - half};
  s.max = {centre.x() + half, centre.y() + half};
  s.height = top;
  p.surfaces.push_back(s);
  return ArmScene(p, {}, {}, {});
}

TEST(SphereDecomposition, SpheresLieInsideTheBoxAndCoverItsMiddle) {
  robot::Shape box;
  box.size[0] = 0.14;
  box.size[1] = 0.07;
  box.size[2] = 0.05;
  const auto spheres = decompose(box, 3);
  ASSERT_GT(spheres.size(), 2u);
  bool centre_covered = false;
  for (const auto& s : spheres) {
    EXPECT_EQ(s.link, 3);
    for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(s.centre[a]) + s.radius, box.size[a] / 2 + 1e-9);
    centre_covered |= s.centre.norm() < s.radius;
  }
  EXPECT_TRUE(centre_covered);
  // Along its length the spheres leave no gap deeper than a few mm on the axis.
  for (double x = -0.035; x <= 0.035; x += 0.005) {
    bool covered = false;
    for (const auto& s : spheres) covered |= (s.centre - Eigen::Vector3d(x, 0, 0)).norm() < s.radius;
    EXPECT_TRUE(covered) << x;
  }
}

TEST(ArmChecker, TheGripperInsideABlockCollidesAndTuckedFarAwayDoesNot) {
  Arm arm;
  const auto reach = arm.pose("reach_side");
  const Eigen::Vector3d g = arm.grasp_point(reach);
  const ArmScene inside = block(g.head<2>(), 0.1, g.z() + 0.02);
  const ArmChecker checker(arm.model, inside, {});
  const auto hit = checker.check(reach);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->obstacle, "block");
  EXPECT_TRUE(hit->link.find("gripper") != std::string::npos || hit->link.find("arm_") != std::string::npos) << hit->link;
  EXPECT_NE(describe(*hit).find("would touch block at"), std::string::npos) << describe(*hit);
  EXPECT_FALSE(checker.check(arm.pose("tucked")).has_value()) << describe(*checker.check(arm.pose("tucked")));

  // 15 cm under the gripper, the stretched arm clears it.
  const ArmScene below = block(g.head<2>(), 0.1, g.z() - 0.15);
  EXPECT_FALSE(ArmChecker(arm.model, below, {}).check(reach).has_value());
  // Moving the base 1 m away takes the arm off the block.
  EXPECT_FALSE(ArmChecker(arm.model, inside, {-1.0, 0.0, 0.0}).check(reach).has_value());
}

TEST(ArmChecker, AHeldJarHangsBelowTheGripper) {
  Arm arm;
  const auto reach = arm.pose("reach_side");
  const Eigen::Vector3d g = arm.grasp_point(reach);
  // 6 cm under grasp_frame: the gripper (3 cm below it, and a surface's
  // 1 cm margin) clears it, a jar of 11.5 cm does not.
  const ArmScene under = block(g.head<2>(), 0.1, g.z() - 0.06);
  const ArmChecker empty(arm.model, under, {});
  EXPECT_FALSE(empty.check(reach).has_value()) << describe(*empty.check(reach));
  const auto hit = empty.holding(HeldObject{}).check(reach);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->link, "the held jar");
}

TEST(ArmChecker, AStraightMotionThroughAColumnCollidesBetweenItsFreeEnds) {
  Arm arm;
  const auto a = arm.pose("tucked"), b = arm.pose("reach_side");
  const Eigen::Vector3d mid = arm.grasp_point((a + b) / 2);
  const ArmScene column = block(mid.head<2>(), 0.04, 2.0);
  const ArmChecker checker(arm.model, column, {});
  ASSERT_TRUE(checker.free(a)) << describe(*checker.check(a));
  ASSERT_TRUE(checker.free(b)) << describe(*checker.check(b));
  const auto m = checker.check_motion(a, b, 0.02);
  EXPECT_FALSE(m.free);
  ASSERT_TRUE(m.collision.has_value());
  EXPECT_EQ(m.collision->obstacle, "block");
  EXPECT_GT(m.fraction, 0.0);
  EXPECT_LT(m.fraction, 1.0);
  EXPECT_FALSE(checker.free(m.at));
  EXPECT_GT(m.configurations, 10);
  // Without the column the same motion is free.
  const ArmChecker nothing(arm.model, block({10, 10}, 0.1, 1.0), {});
  EXPECT_TRUE(nothing.check_motion(a, b).free);
}

}  // namespace
}  // namespace tiago::manipulation
