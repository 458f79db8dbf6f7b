#include "simulator/kinematic_robot.hpp"

#include "common/robot/robot_description.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tiago::sim {
namespace {

constexpr double kG = 9.81;

/// One revolute joint about a horizontal axis (its z is the world's y),
/// carrying a 2 kg ball 0.5 m out along the link's x: a pendulum that is
/// level at q = 0 and hangs at q = pi/2.
robot::RobotDescription pendulum(double effort) {
  return robot::parse_robot(R"(
name: pendulum
joints:
  - {name: swing, type: revolute, parent: base_link, child: arm, xyz: [0, 0, 1], rpy: [-1.5707963268, 0, 0],
     lower: -3, upper: 3, velocity: 2, effort: )" + std::to_string(effort) + R"(, mass: 2.0,
     shapes: [{shape: sphere, radius: 0.05, xyz: [0.5, 0, 0]}]}
lidar: {frame: base_link}
camera: {frame: arm}
)");
}

TEST(LoadModel, GravityAndInertiaOfAPendulum) {
  const auto d = pendulum(20);
  const robot::Kinematics k(d);
  const LoadModel model(k);
  const Eigen::VectorXd level = Eigen::VectorXd::Zero(1), hanging = Eigen::VectorXd::Constant(1, M_PI / 2);
  EXPECT_NEAR(std::abs(model.loads(level).gravity[0]), 2.0 * kG * 0.5, 1e-9) << "m g L when level";
  EXPECT_NEAR(model.loads(hanging).gravity[0], 0.0, 1e-9) << "nothing when it hangs";
  EXPECT_NEAR(model.loads(level).inertia[0], 2.0 * 0.25 + 0.4 * 2.0 * 0.05 * 0.05, 1e-12) << "m L^2 + the ball's own";
  // The torque pulls toward hanging: minus the slope of the potential energy.
  const double h = 1e-6;
  for (double q : {-1.0, 0.3, 1.2}) {
    auto energy = [&](double a) {
      return 2.0 * kG * (k.link_poses(Eigen::VectorXd::Constant(1, a))[1] * Eigen::Vector3d(0.5, 0, 0)).z();
    };
    EXPECT_NEAR(model.loads(Eigen::VectorXd::Constant(1, q)).gravity[0], -(energy(q + h) - energy(q - h)) / (2 * h),
                1e-6)
        << q;
  }
  // A payload at the ball's place doubles the load.
  const Payload jar{2.0, 1, k.link_poses(level)[1] * Eigen::Vector3d(0.5, 0, 0)};
  EXPECT_NEAR(model.loads(level, jar).gravity[0], 2 * model.loads(level).gravity[0], 1e-9);
}

TEST(JointServos, AJointAcceleratesWithWhatItsEffortLeavesOverAndHoldsItsLoad) {
  const auto d = pendulum(20);
  const robot::Kinematics k(d);
  const LoadModel model(k);
  JointServos servos(k);
  const double dt = 0.001;
  // At rest, level: the motor holds m g L.
  servos.step(dt, model.loads(servos.positions()));
  EXPECT_NEAR(std::abs(servos.efforts()[0]), 2.0 * kG * 0.5, 1e-9);
  EXPECT_EQ(servos.positions()[0], 0.0) << "held, not sinking";
  // Swing up: the acceleration is what is left of 20 N m after 9.81 N m.
  ASSERT_FALSE(servos.command({"swing"}, {-1.0}, {}));
  const auto loads = model.loads(servos.positions());
  servos.step(dt, loads);
  const double accel = (20 - std::abs(loads.gravity[0])) / loads.inertia[0];
  EXPECT_NEAR(std::abs(servos.velocities()[0]), accel * dt, 1e-9);
  EXPECT_NEAR(std::abs(servos.efforts()[0]), 20.0, 1e-6) << "all of its effort";
  for (int i = 0; i < 3000; ++i) servos.step(dt, model.loads(servos.positions()));
  EXPECT_NEAR(servos.positions()[0], -1.0, 1e-9) << "it arrives and stops";
  EXPECT_EQ(servos.velocities()[0], 0.0);
  EXPECT_TRUE(servos.overloaded().empty());
}

TEST(JointServos, AJointWhoseLoadExceedsItsEffortSinksUnderIt) {
  const auto d = pendulum(5);  // less than the 9.81 N m it would need
  const robot::Kinematics k(d);
  const LoadModel model(k);
  JointServos servos(k);
  servos.step(0.01, model.loads(servos.positions()));
  ASSERT_EQ(servos.overloaded(), std::vector<int>{0});
  EXPECT_NEAR(std::abs(servos.efforts()[0]), 5.0, 1e-12) << "pushing back with all it has";
  // It sinks toward hanging until its effort can hold what is left of the
  // load: m g L cos(q) = 5 N m.
  for (int i = 0; i < 1000; ++i) servos.step(0.01, model.loads(servos.positions()));
  EXPECT_NEAR(servos.positions()[0], std::acos(5.0 / (2.0 * kG * 0.5)), 0.05);
}

}  // namespace
}  // namespace tiago::sim
