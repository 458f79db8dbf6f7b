#include "common/robot/kinematics.hpp"

#include "common/config.hpp"

#include <gtest/gtest.h>

namespace tiago::robot {
namespace {

class TiagoKinematics : public ::testing::Test {
 protected:
  RobotDescription d = load_robot(default_robot_file());
  Kinematics k{d};
};

TEST_F(TiagoKinematics, ReadsTheShippedDescription) {
  EXPECT_EQ(d.name, "tiago");
  EXPECT_EQ(k.joint_names().size(), 12u) << "torso, 7 arm, 2 fingers, 2 head";
  EXPECT_EQ(d.lidar.beams, 667);
  EXPECT_NEAR(d.base.max_wheel_speed * d.base.wheel_radius, 1.0, 0.001) << "10.15 rad/s is 1.0 m/s";
  EXPECT_NEAR(d.joint("arm_4_joint").upper, 2.29, 1e-12);
}

TEST_F(TiagoKinematics, TakesJointStatesByNameAndPlacesBaseLinkInTheWorld) {
  const auto q = k.with_positions({"head_2_joint", "no_such_joint", "torso_lift_joint"}, {-0.5, 9.0, 0.2}, k.neutral());
  EXPECT_EQ(q[k.joint_index("head_2_joint")], -0.5);
  EXPECT_EQ(q[k.joint_index("torso_lift_joint")], 0.2);
  EXPECT_EQ(q[k.joint_index("arm_1_joint")], k.neutral()[k.joint_index("arm_1_joint")]) << "others untouched";
  const auto base = k.base_link_in_world(1.0, 2.0, M_PI / 2);
  EXPECT_TRUE(base.translation().isApprox(Eigen::Vector3d(1.0, 2.0, d.base.base_link_height)));
  EXPECT_TRUE((base.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12)) << "facing +y";
}

TEST_F(TiagoKinematics, TorsoLiftMovesTheHeadCameraStraightUp) {
  auto q = k.neutral();
  // base_link 0.0985 above the floor is not part of the tree: heights here
  // are from base_link. Camera: torso 0.193 + 0.597 + head 0.098 + 0.08.
  const Eigen::Isometry3d cam0 = k.pose("head_camera_link", q);
  EXPECT_NEAR(cam0.translation().z(), 0.193 + 0.597 + 0.098 + 0.08, 1e-9);
  EXPECT_NEAR(cam0.translation().x(), -0.062 + 0.182 + 0.005 + 0.0908, 1e-9);
  EXPECT_NEAR(cam0.translation().y(), 0.0, 1e-9);
  // With the head at zero the camera looks straight ahead (x), z up.
  EXPECT_TRUE(cam0.linear().col(0).isApprox(Eigen::Vector3d::UnitX(), 1e-6));
  EXPECT_TRUE(cam0.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-6));
  q[k.joint_index("torso_lift_joint")] = 0.3;
  const Eigen::Isometry3d cam1 = k.pose("head_camera_link", q);
  EXPECT_NEAR(cam1.translation().z() - cam0.translation().z(), 0.3, 1e-9);
}

TEST_F(TiagoKinematics, HeadTiltPitchesTheCameraDown) {
  auto q = k.neutral();
  q[k.joint_index("head_2_joint")] = -0.5;
  const Eigen::Isometry3d cam = k.pose("head_camera_link", q);
  const Eigen::Vector3d forward = cam.linear().col(0);
  EXPECT_LT(forward.z(), -0.4) << "negative head_2 looks down (as the course's look-at-counter pose)";
  EXPECT_NEAR(std::asin(-forward.z()), 0.5, 1e-6);
}

TEST_F(TiagoKinematics, FingersOpenSymmetricallyAboutTheGraspFrame) {
  auto q = k.neutral();
  q[k.joint_index("gripper_left_finger_joint")] = 0.03;
  q[k.joint_index("gripper_right_finger_joint")] = 0.03;
  const Eigen::Isometry3d grasp = k.pose("grasp_frame", q);
  const Eigen::Vector3d left = k.pose("gripper_left_finger_link", q).translation();
  const Eigen::Vector3d right = k.pose("gripper_right_finger_link", q).translation();
  EXPECT_NEAR((left - right).norm(), 0.06, 1e-9);
  EXPECT_TRUE(((left + right) / 2).isApprox(grasp.translation(), 1e-9));
}

TEST_F(TiagoKinematics, LidarSitsInFrontOfTheBaseAtWheelHeight) {
  const Eigen::Isometry3d lidar = k.pose("base_laser_link", k.neutral());
  EXPECT_NEAR(lidar.translation().x(), 0.202, 1e-12);
  EXPECT_NEAR(lidar.translation().z() + d.base.base_link_height, 0.0945, 1e-12);
}

TEST_F(TiagoKinematics, NamedPoseSetsOnlyItsJoints) {
  auto q = k.with_pose("look_at_counter", k.neutral());
  EXPECT_DOUBLE_EQ(q[k.joint_index("head_2_joint")], -0.55);
  EXPECT_DOUBLE_EQ(q[k.joint_index("arm_1_joint")], k.neutral()[k.joint_index("arm_1_joint")]);
  EXPECT_THROW(k.with_pose("dance", q), std::out_of_range);
}

TEST_F(TiagoKinematics, TheArmCarriesTheGripperButNotTheHead) {
  const int arm = k.link_index("arm_1_link"), torso = k.link_index("torso_lift_link");
  EXPECT_TRUE(k.carries(arm, k.link_index("gripper_left_finger_link")));
  EXPECT_TRUE(k.carries(arm, arm));
  EXPECT_FALSE(k.carries(arm, k.link_index("head_2_link")));
  EXPECT_FALSE(k.carries(arm, torso)) << "a child does not carry its parent";
  EXPECT_TRUE(k.carries(torso, k.link_index("head_2_link")));
  EXPECT_TRUE(k.carries(0, arm)) << "base_link carries everything";
}

TEST(RobotDescription, RejectsBrokenTrees) {
  auto err = [](const std::string& yaml) -> std::string {
    try {
      parse_robot(yaml, "r.yaml");
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  const std::string lidar = "lidar: {frame: base_link}\ncamera: {frame: base_link}\n";
  EXPECT_EQ(err(lidar), "");
  EXPECT_NE(err(lidar + "joints: [{name: j, type: revolute, parent: nowhere, child: a, velocity: 1, effort: 1}]\n")
                .find("joints[0].parent"),
            std::string::npos);
  EXPECT_NE(err(lidar + "joints: [{name: j, type: revolute, parent: base_link, child: a, lower: 1, upper: 0, "
                        "velocity: 1, effort: 1}]\n")
                .find("lower <= upper"),
            std::string::npos);
  EXPECT_NE(err(lidar + "poses: {p: {j: 1}}\n").find("poses.p.j"), std::string::npos);
  EXPECT_NE(err("lidar: {frame: eye}\n").find("lidar.frame"), std::string::npos);
}

}  // namespace
}  // namespace tiago::robot
