#include "simulator/robot_multibody.hpp"

#include "common/robot/kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

namespace tiago::sim {
namespace {

TEST(RobotMultibody, ForwardKinematicsMatchesSimbodysBodyPoses) {
  const auto d = robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml");
  const robot::Kinematics k(d);
  const RobotMultibody simbody(d);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd q(static_cast<Eigen::Index>(k.joint_names().size()));
    for (std::size_t i = 0; i < k.joint_names().size(); ++i) {
      const auto& j = d.joint(k.joint_names()[i]);
      q[static_cast<Eigen::Index>(i)] = std::uniform_real_distribution<double>(j.lower, j.upper)(rng);
    }
    const auto ours = k.link_poses(q);
    const auto theirs = simbody.child_link_poses(q);
    ASSERT_EQ(theirs.size(), d.joints.size());
    for (std::size_t i = 0; i < d.joints.size(); ++i) {
      const auto& mine = ours[static_cast<std::size_t>(k.link_index(d.joints[i].child))];
      EXPECT_LT((mine.translation() - theirs[i].translation()).norm(), 1e-9) << d.joints[i].child;
      EXPECT_LT((mine.linear() - theirs[i].linear()).norm(), 1e-9) << d.joints[i].child;
    }
  }
}

}  // namespace
}  // namespace tiago::sim
