#include "simulator/simulation.hpp"

#include "common/robot/pose_filter.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>

namespace tiago::sim {
namespace {

constexpr double kDt = 0.01;

/// These tests command the wheels once and step on: commands that never
/// expire (the timeout's own tests below set it).
SimulationOptions once(SimulationOptions o = {}) {
  o.command_timeout = 0;
  return o;
}

Simulation kitchen_sim(const SimulationOptions& options = once()) {
  return Simulation(load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"),
                    robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"), options);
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

TEST(Simulation, TheTopDownPictureShowsThePathDrivenThePathsPlannedAndWhereTheJarsStood) {
  auto sim = kitchen_sim();
  const double r = sim.description().base.wheel_radius;
  drive(sim, 1, 1, 5.0, [&] { return 1.0 - sim.base_pose().x; }, r);
  ASSERT_GE(sim.trail().size(), 20u) << "a point every 5 cm";
  EXPECT_NEAR(sim.trail().back().x(), sim.base_pose().x, 0.06);
  // A planned path that the robot did not follow, south of the start.
  const std::vector<std::vector<Eigen::Vector2d>> planned{{{0.0, -0.5}, {0.6, -0.5}}};
  const auto img = sim.top_down_image(planned);
  const auto& w = sim.world();
  // Halfway, under the robot's body no more: 0.5 m along x from the start.
  auto pixel = [&](double x, double y) {
    const int u = static_cast<int>((x - w.min.x()) / 0.01), v = static_cast<int>((w.max.y() - y) / 0.01);
    const auto i = static_cast<std::size_t>(3 * (v * img.width + u));
    return std::array<int, 3>{img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
  };
  EXPECT_EQ(pixel(0.1, 0.0), (std::array<int, 3>{30, 170, 60})) << "the trail is drawn";
  EXPECT_NE(pixel(0.1, 0.3), (std::array<int, 3>{30, 170, 60})) << "and nowhere else";
  EXPECT_EQ(pixel(0.3, -0.5), (std::array<int, 3>{40, 90, 220})) << "the planned path is drawn";
  const auto& jar = w.jars.front();
  EXPECT_EQ(pixel(jar.base.x() + jar.radius + 0.02, jar.base.y()), (std::array<int, 3>{240, 140, 0}))
      << "a ring round where the jar stood";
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
  EXPECT_EQ(std::count_if(sim.contacts().begin(), sim.contacts().end(),
                          [](const ContactEvent& c) { return c.robot_part == "base"; }),
            1)
      << "pressing on counts one contact of the base";
  EXPECT_EQ(sim.contacts().back().other, "counter_plinth");
  EXPECT_EQ(sim.base().left_speed(), 0.0);
}

TEST(Simulation, TheOdometryCountsTheWheelsExactlyWithoutNoiseAndDriftsWithIt) {
  auto exact = kitchen_sim();
  SimulationOptions noisy_options = once();
  noisy_options.sensor_noise = true;
  noisy_options.seed = 3;
  Simulation noisy(load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"),
                   robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"), noisy_options);
  for (Simulation* sim : {&exact, &noisy}) {
    // An arc, then on into the counter's plinth: the wheels count no move the base did not make.
    ASSERT_FALSE(sim->command_wheels(4, 5));
    for (int i = 0; i < 300; ++i) sim->step(kDt);
    ASSERT_FALSE(sim->command_wheels(8, 8));
    for (int i = 0; i < 600; ++i) sim->step(kDt);
  }
  ASSERT_GT(exact.collisions(), 0u);
  // The odom frame starts where the run did: the stock kitchen's robot_start
  // is the origin, facing +x. Step by step along the chord, as encoders are
  // integrated, it stays within a micrometre of the arcs driven.
  EXPECT_NEAR(exact.odometry().x, exact.base_pose().x, 1e-5);
  EXPECT_NEAR(exact.odometry().y, exact.base_pose().y, 1e-5);
  EXPECT_NEAR(exact.odometry().yaw, exact.base_pose().yaw, 1e-9);
  const double off = std::hypot(noisy.odometry().x - noisy.base_pose().x, noisy.odometry().y - noisy.base_pose().y);
  EXPECT_GT(off, 1e-4) << "each wheel's radius off by its drawn fraction";
  EXPECT_LT(off, 0.1) << "a percent or so of the path";
}

TEST(Simulation, ThePoseFilterOnTheNoisySensorsStaysNearerTheTruthThanTheGps) {
  SimulationOptions options = once();
  options.sensor_noise = true;
  options.seed = 5;
  const auto robot = robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml");
  Simulation sim(load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml"), robot, options);
  robot::PoseFilter filter(robot.base, robot.localisation);
  double raw_sq = 0, filtered_sq = 0, heading_sq = 0, worst = 0;
  int n = 0;
  // Still, then a turn on the spot, an arc, a turn the other way: 12 s.
  for (int i = 0; i < 1200; ++i) {
    const int phase = i / 200;
    const double l[] = {0, -3, 5, 5, 3, 0}, r[] = {0, 3, 6, 4, -3, 0};
    if (i % 200 == 0) {
      ASSERT_FALSE(sim.command_wheels(l[phase], r[phase]));
    }
    sim.step(kDt);
    const Pose2 gps = sim.measured_pose();
    const Pose2& odom = sim.odometry();
    const auto e = filter.step({odom.x, odom.y, odom.yaw}, gps.x, gps.y, gps.yaw);
    const Pose2& truth = sim.base_pose();
    if (i < 100) continue;
    const double err = std::hypot(e.x - truth.x, e.y - truth.y);
    raw_sq += std::pow(gps.x - truth.x, 2) + std::pow(gps.y - truth.y, 2);
    filtered_sq += err * err;
    heading_sq += std::pow(std::remainder(e.yaw - truth.yaw, 2 * M_PI), 2);
    worst = std::max(worst, err);
    ++n;
  }
  const double raw = std::sqrt(raw_sq / n), filtered = std::sqrt(filtered_sq / n);
  std::cout << "FIGURE pose_gps_rms_m " << raw << "\nFIGURE pose_filtered_rms_m " << filtered
            << "\nFIGURE pose_filtered_max_m " << worst << "\nFIGURE pose_filtered_heading_rms_rad "
            << std::sqrt(heading_sq / n) << "\n";
  EXPECT_LT(filtered, raw / 3);
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(std::sqrt(heading_sq / n), robot.localisation.compass_sigma / 2);
}

TEST(Simulation, AWheelCommandOlderThanTheTimeoutStopsTheBase) {
  // A 0.2 s burst at full speed, then silence: a client that died.
  auto sim = kitchen_sim(SimulationOptions{});
  ASSERT_EQ(sim.options().command_timeout, 0.25);
  const auto& b = sim.description().base;
  ASSERT_FALSE(sim.command_wheels(b.max_wheel_speed, b.max_wheel_speed));
  for (int i = 0; i < 20; ++i) sim.step(kDt);
  for (int i = 0; i < 300; ++i) sim.step(kDt);
  EXPECT_EQ(sim.base().left_speed(), 0.0);
  EXPECT_EQ(sim.base().right_speed(), 0.0);
  // Up to full speed within the timeout, then braking: the wheels' own
  // figures bound the way, far short of the 2 m a stale command drove.
  const double v = b.max_wheel_acceleration * 0.26 * b.wheel_radius;
  const double bound = v * 0.26 + v * v / (2 * b.max_wheel_acceleration * b.wheel_radius);
  EXPECT_LT(sim.base_pose().x, bound + 1e-3);
  EXPECT_GT(sim.base_pose().x, 0.5 * bound);
  EXPECT_EQ(sim.collisions(), 0u);
}

TEST(Simulation, AWheelCommandRepeatedWithinTheTimeoutKeepsTheBaseGoing) {
  auto sim = kitchen_sim(SimulationOptions{});
  for (int i = 0; i < 100; ++i) {
    if (i % 20 == 0) {
      ASSERT_FALSE(sim.command_wheels(2.0, 2.0));  // every 0.2 s
    }
    sim.step(kDt);
  }
  EXPECT_NEAR(sim.base().left_speed(), 2.0, 1e-9) << "never expired";
  // A stop needs no repeating: zero commands do not expire into anything.
  ASSERT_FALSE(sim.command_wheels(0, 0));
  for (int i = 0; i < 100; ++i) sim.step(kDt);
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
  const double start = sim.joints().positions()[i];
  EXPECT_EQ(start, sim.description().poses.at("tucked").at("torso_lift_joint")) << "a run starts tucked";
  ASSERT_FALSE(sim.command_joints({"torso_lift_joint"}, {0.35}, {}));
  sim.step(1.0);
  EXPECT_NEAR(sim.joints().positions()[i], start + 0.07, 1e-9) << "0.07 m/s";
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

namespace tiago::sim {
namespace {

/// Moves the arm to `pose`, lets the jars settle (and sleep), then puts jar
/// 0 with its axis through the grasp point, floating, as if the arm had
/// reached it.
void jar_between_the_fingers(Simulation& sim, const std::string& pose) {
  const auto q = sim.kinematics().with_pose(pose, sim.joints().positions());
  std::vector<double> target(q.data(), q.data() + q.size());
  ASSERT_FALSE(sim.command_joints(sim.kinematics().joint_names(), target, {}));
  ASSERT_FALSE(sim.command_gripper(0.045, 16));
  for (int i = 0; i < 500; ++i) sim.step(kDt);
  ASSERT_TRUE(sim.physics().asleep());
  const Eigen::Isometry3d grasp = sim.frame_in_world("grasp_frame");
  ASSERT_LT(std::abs(grasp.linear().col(1).z()), 0.3) << "the fingers close horizontally in pose " << pose;
  Eigen::Isometry3d jar = Eigen::Isometry3d::Identity();
  jar.translate(grasp.translation() - Eigen::Vector3d(0, 0, sim.world().jars[0].height / 2));
  sim.physics().place(0, jar, /*wake=*/false);
}

TEST(Simulation, TheArmHoldsItselfInEveryNamedPoseWithinItsEffortLimits) {
  auto sim = kitchen_sim();
  const auto& k = sim.kinematics();
  for (const auto& [name, joints] : sim.description().poses) {
    std::vector<std::string> names;
    std::vector<double> positions;
    for (const auto& [joint, q] : joints) {
      names.push_back(joint);
      positions.push_back(q);
    }
    ASSERT_FALSE(sim.command_joints(names, positions, {})) << name;
    for (int i = 0; i < 500; ++i) sim.step(kDt);
    const Eigen::VectorXd effort = sim.joint_efforts();
    for (std::size_t j = 0; j < names.size(); ++j) {
      const int i = k.joint_index(names[j]);
      EXPECT_NEAR(sim.joints().positions()[i], positions[j], 1e-9) << name << ": " << names[j] << " got there";
      EXPECT_LT(std::abs(effort[i]), sim.description().joint(names[j]).effort) << name << ": " << names[j];
    }
    EXPECT_TRUE(sim.joints().overloaded().empty()) << name;
  }
  // Stretched out sideways, the shoulder carries the arm: several N m.
  EXPECT_GT(std::abs(sim.joint_efforts()[k.joint_index("arm_2_joint")]), 5.0);
}

TEST(Simulation, TheArmSweptThroughAJarOnTheCounterPushesIt) {
  auto sim = kitchen_sim();
  sim.teleport({0.5, -0.5, 0.0});  // open floor: stretch the arm out to the side, the gripper at jar height
  auto q = sim.kinematics().with_pose("reach_side", sim.joints().positions());
  q[sim.kinematics().joint_index("torso_lift_joint")] = 0.2;
  ASSERT_FALSE(sim.command_joints(sim.kinematics().joint_names(), std::vector<double>(q.data(), q.data() + q.size()), {}));
  for (int i = 0; i < 500; ++i) sim.step(kDt);
  // The gripper body's centre, in the base's frame.
  const Eigen::Vector3d body = sim.base_footprint().inverse() * sim.frame_in_world("gripper_link") *
                               Eigen::Vector3d(0.04, 0, 0);
  const double reach = body.head<2>().norm(), angle = std::atan2(body.y(), body.x());
  const Eigen::Vector3d jar = sim.physics().pose(0).translation();
  ASSERT_GT(body.z(), jar.z() + 0.01);
  ASSERT_LT(body.z(), jar.z() + sim.world().jars[0].height - 0.01);
  // The base stands so that turning it left sweeps the gripper through the
  // honey jar; it starts 0.3 rad short of it.
  sim.teleport({jar.x() - reach, jar.y(), -angle - 0.3});
  for (int i = 0; i < 100; ++i) sim.step(kDt);
  ASSERT_TRUE(sim.physics().asleep());
  ASSERT_EQ(sim.physics().pose(0).translation(), jar) << "nothing touched it yet";
  ASSERT_FALSE(sim.command_wheels(-1.0, 1.0));
  for (int i = 0; i < 300 && sim.base_pose().yaw < -angle + 0.3; ++i) sim.step(kDt);
  ASSERT_FALSE(sim.command_wheels(0, 0));
  for (int i = 0; i < 200; ++i) sim.step(kDt);
  EXPECT_GT((sim.physics().pose(0).translation() - jar).head<2>().norm(), 0.03) << "the gripper pushed it along";
  // The judge hears of it: the gripper touched a jar it was not grasping,
  // once however often it met the jar again as it pushed.
  const auto n = std::count_if(sim.contacts().begin(), sim.contacts().end(), [](const ContactEvent& c) {
    return c.other == "honey_jar" && c.robot_part == "gripper_link";
  });
  EXPECT_EQ(n, 1);
}

TEST(SimulationContacts, TheArmSweptThroughAWorktopIsReported) {
  auto sim = kitchen_sim();
  auto q = sim.kinematics().with_pose("reach_side", sim.joints().positions());
  q[sim.kinematics().joint_index("torso_lift_joint")] = 0.0;
  const std::vector<double> reach(q.data(), q.data() + q.size());
  // Stretched out on open floor the arm touches nothing.
  sim.teleport({0.5, -0.5, 0.0});
  ASSERT_FALSE(sim.command_joints(sim.kinematics().joint_names(), reach, {}));
  for (int i = 0; i < 500; ++i) sim.step(kDt);
  ASSERT_TRUE(sim.contacts().empty()) << sim.contacts()[0].robot_part << " touched " << sim.contacts()[0].other;
  // The arm reaches out to the robot's right, below the worktop's top.
  // The base stands west of the east counter so that turning it left
  // sweeps the hand from the open floor into the counter at (1.8, -0.3);
  // it starts 0.8 rad short of that.
  const Eigen::Vector3d hand = sim.base_footprint().inverse() * sim.frame_in_world("gripper_link").translation();
  ASSERT_LT(hand.y(), -0.6) << "to the right";
  ASSERT_LT(hand.z(), 0.83) << "below the worktop";
  const double out = hand.head<2>().norm(), angle = std::atan2(hand.y(), hand.x());
  sim.teleport({1.8 - out, -0.3, -angle - 0.8});
  for (int i = 0; i < 10; ++i) sim.step(kDt);
  ASSERT_TRUE(sim.contacts().empty()) << sim.contacts()[0].robot_part << " touched " << sim.contacts()[0].other;
  ASSERT_FALSE(sim.command_wheels(-1.0, 1.0));
  for (int i = 0; i < 300 && sim.base_pose().yaw < -angle; ++i) sim.step(kDt);
  ASSERT_FALSE(sim.command_wheels(0, 0));
  for (int i = 0; i < 100; ++i) sim.step(kDt);
  ASSERT_FALSE(sim.contacts().empty());
  const auto& c = sim.contacts()[0];
  EXPECT_TRUE(c.other == "counter_top" || c.other == "counter_cabinet") << c.other;
  EXPECT_TRUE(c.robot_part.find("arm") != std::string::npos || c.robot_part.find("gripper") != std::string::npos)
      << c.robot_part;
  EXPECT_GT(c.where.x(), 1.4) << "at the counter";
  EXPECT_EQ(sim.collisions(), sim.contacts().size());
}

TEST(SimulationContacts, TheOpenFingersMeetAJarAtItsGraspZone) {
  // The gripper opens to the jar's diameter; the world file's grasp zone
  // (grasp_radius 0.04 of the 0.045 m jar) is where the fingers meet it.
  const auto contacts_with_a_jar_beside_the_left_finger = [](double centre_from_grasp_point) {
    auto sim = kitchen_sim();
    sim.teleport({0.5, -0.5, 0.0});  // open floor below the arm
    jar_between_the_fingers(sim, "reach_side");
    const Eigen::Isometry3d grasp = sim.frame_in_world("grasp_frame");
    Eigen::Isometry3d jar = Eigen::Isometry3d::Identity();
    jar.translate(grasp.translation() + centre_from_grasp_point * grasp.linear().col(1) -
                  Eigen::Vector3d(0, 0, sim.world().jars[0].height / 2));
    sim.physics().place(0, jar, /*wake=*/false);
    for (int i = 0; i < 5; ++i) sim.step(kDt);
    return sim.contacts().size();
  };
  // The open left finger's outer face is 0.055 m from the grasp point.
  EXPECT_EQ(contacts_with_a_jar_beside_the_left_finger(0.055 + 0.045 - 0.003), 0u)
      << "3 mm into the jar's outside, clear of its grasp zone";
  EXPECT_EQ(contacts_with_a_jar_beside_the_left_finger(0.055 + 0.040 - 0.005), 1u) << "5 mm into its grasp zone";
}

TEST(SimulationGrasp, FingersCloseOnAJarHoldItWhileLiftingAndLetItFall) {
  auto sim = kitchen_sim();
  sim.teleport({0.5, -0.5, 0.0});  // open floor below the arm
  jar_between_the_fingers(sim, "reach_side");
  ASSERT_FALSE(sim.command_gripper(0.0, 16));
  for (int i = 0; i < 100; ++i) sim.step(kDt);
  const auto [fl, fr] = sim.finger_forces();
  EXPECT_GE(fl, sim.description().gripper.grasp_force_threshold);
  EXPECT_GE(fr, sim.description().gripper.grasp_force_threshold);
  ASSERT_TRUE(sim.held_jar()) << "both fingers press: the jar is held";
  const int shoulder = sim.kinematics().joint_index("arm_2_joint");
  const double holding = std::abs(sim.joint_efforts()[shoulder]);
  const auto& fingers = sim.description().gripper.finger_joints;
  EXPECT_NEAR(sim.joints().positions()[sim.kinematics().joint_index(fingers[0])], sim.world().jars[0].grasp_radius,
              1e-9) << "the finger stopped on the jar";
  const Eigen::Vector3d before = sim.physics().pose(0).translation();
  // Lift with the torso: 0.2 m at 0.07 m/s.
  const int torso = sim.kinematics().joint_index("torso_lift_joint");
  ASSERT_FALSE(sim.command_joints({"torso_lift_joint"}, {sim.joints().positions()[torso] + 0.2}, {}));
  for (int i = 0; i < 400; ++i) sim.step(kDt);
  EXPECT_TRUE(sim.joints().overloaded().empty());
  const Eigen::Vector3d lifted = sim.physics().pose(0).translation();
  EXPECT_NEAR(lifted.z() - before.z(), 0.2, 0.005) << "slips less than 5 mm";
  EXPECT_NEAR((lifted - before).head<2>().norm(), 0.0, 0.005);
  // Open: it is not held any more and falls to the floor.
  ASSERT_FALSE(sim.command_gripper(0.045, 16));
  for (int i = 0; i < 200; ++i) sim.step(kDt);
  EXPECT_FALSE(sim.held_jar());
  EXPECT_LT(sim.physics().pose(0).translation().z(), 0.01);
  EXPECT_LT(std::abs(sim.joint_efforts()[shoulder]), holding) << "the jar weighed on the shoulder";
}

TEST(SimulationGrasp, AJarLetGoJustAboveTheTableStandsUprightOnIt) {
  auto sim = kitchen_sim();
  // The reach_side grasp point is 0.63 m ahead and 0.74 m to the right of
  // the base: put it over the kitchen table's centre (-0.65, -1.43).
  sim.teleport({-0.65 - 0.632, -1.43 + 0.737, 0.0});
  jar_between_the_fingers(sim, "reach_side");
  ASSERT_FALSE(sim.command_gripper(0.0, 16));
  for (int i = 0; i < 100; ++i) sim.step(kDt);
  ASSERT_TRUE(sim.held_jar());
  const double bottom = sim.physics().pose(0).translation().z();
  ASSERT_GT(bottom, 0.74);
  ASSERT_LT(bottom, 0.76) << "the jar hangs just above the table top";
  ASSERT_FALSE(sim.command_gripper(0.045, 16));
  for (int i = 0; i < 200; ++i) sim.step(kDt);
  EXPECT_FALSE(sim.held_jar());
  const Eigen::Isometry3d placed = sim.physics().pose(0);
  EXPECT_NEAR(placed.translation().z(), 0.74, 0.003) << "on the table top";
  EXPECT_LT(std::acos(std::clamp(placed.linear().col(2).z(), -1.0, 1.0)) * 180 / M_PI, 2.0) << "upright";
}

TEST(SimulationGrasp, ClosingOnEmptyAirGivesNoForceAndHoldsNothing) {
  auto sim = kitchen_sim();
  ASSERT_FALSE(sim.command_gripper(0.0, 16));
  for (int i = 0; i < 200; ++i) sim.step(kDt);
  EXPECT_EQ(sim.finger_forces().first, 0.0);
  EXPECT_EQ(sim.finger_forces().second, 0.0);
  EXPECT_FALSE(sim.held_jar());
  const auto& fingers = sim.description().gripper.finger_joints;
  EXPECT_EQ(sim.joints().positions()[sim.kinematics().joint_index(fingers[0])], 0.0) << "fully closed";
}

TEST(SimulationGrasp, AWeakGripPressesButDoesNotHold) {
  auto sim = kitchen_sim();
  sim.teleport({0.5, -0.5, 0.0});
  jar_between_the_fingers(sim, "reach_side");
  ASSERT_FALSE(sim.command_gripper(0.0, 5));  // below the 10 N threshold
  for (int i = 0; i < 100; ++i) sim.step(kDt);
  EXPECT_DOUBLE_EQ(sim.finger_forces().first, 5.0);
  EXPECT_FALSE(sim.held_jar());
}

}  // namespace
}  // namespace tiago::sim

namespace tiago::sim {
namespace {

TEST(SimulationMotions, AChairIsPushedAlongItsPathAtItsTimeAndStopsTheBase) {
  auto world = load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  const auto& chair = std::find_if(world.chairs.begin(), world.chairs.end(),
                                   [](const auto& c) { return c.name == "chair_5"; })->place;
  // From its place 1 m east along open floor at 0.5 m/s, from t = 1 s.
  world.motions.push_back({"chair_5", 1.0, 0.5, {{chair.x, chair.y}, {chair.x + 1.0, chair.y}}});
  Simulation sim(world, robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"), once());
  auto seat = [&] { return sim.world().fixture("chair_5_seat").pose.translation(); };
  const Eigen::Vector3d before = seat();
  for (int i = 0; i < 100; ++i) sim.step(kDt);
  EXPECT_NEAR((seat() - before).norm(), 0.0, 1e-12) << "not before its time";
  for (int i = 0; i < 100; ++i) sim.step(kDt);
  EXPECT_NEAR(seat().x() - before.x(), 0.5, 1e-9) << "1 s at 0.5 m/s";
  EXPECT_NEAR(seat().y(), before.y(), 1e-12);
  for (int i = 0; i < 300; ++i) sim.step(kDt);
  EXPECT_NEAR(seat().x() - before.x(), 1.0, 1e-9) << "stops at the path's end";
  // The lidar sees it where it now is, and the base stops on it.
  sim.teleport({before.x() + 1.0, before.y() + 0.7, -M_PI / 2});
  ASSERT_FALSE(sim.command_wheels(3, 3));
  for (int i = 0; i < 300; ++i) sim.step(kDt);
  EXPECT_GT(sim.base_pose().y, before.y() + 0.21 + 0.1) << "stopped by the moved chair's legs";
  EXPECT_LT(sim.base_pose().y, before.y() + 0.6);
  EXPECT_TRUE(std::any_of(sim.contacts().begin(), sim.contacts().end(), [](const ContactEvent& c) {
    return c.robot_part == "base" && c.other.rfind("chair_5_", 0) == 0;
  }));
}

TEST(SimulationMotions, AChairPushedAtTheRobotStopsTouchingItAndGoesOnOnceTheRobotIsOutOfTheWay) {
  auto world = load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  const auto& chair = std::find_if(world.chairs.begin(), world.chairs.end(),
                                   [](const auto& c) { return c.name == "chair_5"; })->place;
  world.motions.push_back({"chair_5", 0.5, 0.5, {{chair.x, chair.y}, {chair.x + 1.5, chair.y}}});
  Simulation sim(world, robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"));
  // The robot stands 1.1 m east of the chair, facing north, in its path.
  sim.teleport({chair.x + 1.1, chair.y, M_PI / 2});
  auto seat = [&] { return sim.world().fixture("chair_5_seat").pose.translation(); };
  const Eigen::Vector3d before = seat();
  auto chair_contacts = [&] {
    return std::count_if(sim.contacts().begin(), sim.contacts().end(), [](const ContactEvent& c) {
      return c.robot_part == "base" && c.other.rfind("chair_5_", 0) == 0;
    });
  };
  for (int i = 0; i < 400; ++i) sim.step(kDt);  // 4 s: it would be 1.75 m along, through the robot
  const double held = seat().x() - before.x();
  EXPECT_GT(held, 0.3) << "pushed until it meets the robot";
  EXPECT_LT(held, 1.1 - 0.265) << "not through the robot";
  EXPECT_EQ(chair_contacts(), 1) << "the meeting is a contact, told once";
  EXPECT_NEAR(sim.base_pose().x, chair.x + 1.1, 1e-9) << "the chair does not push the robot";
  for (int i = 0; i < 100; ++i) sim.step(kDt);
  EXPECT_NEAR(seat().x() - before.x(), held, 1e-12) << "it waits while the robot stays";
  // With the robot out of its way, the push goes on to the end of its path.
  sim.teleport({chair.x + 1.1, chair.y + 1.0, M_PI / 2});
  for (int i = 0; i < 500; ++i) sim.step(kDt);
  EXPECT_NEAR(seat().x() - before.x(), 1.5, 1e-9);
  EXPECT_EQ(chair_contacts(), 1);
}

}  // namespace
}  // namespace tiago::sim
