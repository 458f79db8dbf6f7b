// Manipulation tasks on the simulator's own robot and jars (tiago::sim_core
// in this process, no DDS): the task sees the joints and the fingers as
// joint_states and gripper/state report them; the test judges by the
// simulator's jar poses.
#include "services/manipulation/task.hpp"
#include "simulator/simulation.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <chrono>
#include <functional>
#include <random>
#include <regex>

namespace tiago::manipulation {
namespace {

const std::string kWorld = TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml";

/// The robot parked in front of the counter, facing the honey jar.
struct Bench {
  Bench() : Bench(world()) {}
  explicit Bench(sim::World w) : sim(std::move(w), robot::load_robot(robot::default_robot_file())), ik(sim.kinematics()) {}
  static sim::World world() {
    auto w = sim::load_world(kWorld);
    const auto& honey = w.jars[0];
    w.robot_start = {honey.base.x() - 0.62, honey.base.y(), 0.0};
    return w;
  }
  ArmState state() const {
    ArmState s;
    s.q = sim.joints().positions();
    const auto& k = sim.kinematics();
    const auto& f = sim.description().gripper.finger_joints;
    s.left_finger = s.q[k.joint_index(f[0])];
    s.right_finger = s.q[k.joint_index(f[1])];
    std::tie(s.left_force, s.right_force) = sim.finger_forces();
    return s;
  }
  /// Runs `task` to its end (at most `limit` s, or until `stop()`), sending its commands.
  void run(Task& task, double limit = 40, const std::function<bool()>& stop = {}) {
    const auto& k = sim.kinematics();
    const double end = sim.time() + limit;
    while (!task.done() && sim.time() < end && !(stop && stop())) {
      const auto cmd = task.update(state(), sim.time());
      if (cmd.joints) {
        std::vector<std::string> names;
        std::vector<double> pos, vel;
        for (std::size_t i = 0; i < k.joint_names().size(); ++i) {
          if ((*cmd.velocities)[static_cast<Eigen::Index>(i)] <= 0) continue;  // the fingers
          names.push_back(k.joint_names()[i]);
          pos.push_back((*cmd.joints)[static_cast<Eigen::Index>(i)]);
          vel.push_back((*cmd.velocities)[static_cast<Eigen::Index>(i)]);
        }
        ASSERT_FALSE(sim.command_joints(names, pos, vel).has_value());
      }
      if (cmd.gripper_position) {
        ASSERT_FALSE(sim.command_gripper(*cmd.gripper_position, cmd.gripper_force).has_value());
      }
      sim.step(0.01);
    }
  }
  /// Runs a grasp's plan to its end: it must succeed and leave jar `i` lifted.
  void grasp(const Plan& plan, std::size_t i = 0) {
    ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
    const double z = jar(i).translation().z();
    Task task(plan.steps, sim.kinematics(), config);
    run(task);
    ASSERT_EQ(task.error(), TaskError::kOk) << task.message() << " in " << task.phase();
    EXPECT_GT(jar(i).translation().z(), z + 0.08) << "lifted";
  }
  /// A jar's centre in base_link, as perception would give it.
  Eigen::Vector3d in_base(const Eigen::Vector3d& world_point) const {
    const auto& p = sim.base_pose();
    return sim.kinematics().base_link_in_world(p.x, p.y, p.yaw).inverse() * world_point;
  }
  Eigen::Isometry3d jar(std::size_t i) { return sim.objects()[i].pose; }

  sim::Simulation sim;
  IkSolver ik;
  TaskConfig config;
};

double tilt(const Eigen::Isometry3d& T) { return std::acos(std::clamp(T.linear()(2, 2), -1.0, 1.0)); }

TEST(ManipulationTask, GraspsTheJarInFrontLiftsItAndPutsItBackUpright) {
  Bench b;
  const auto start = b.jar(0);
  const double h = b.sim.world().jars[0].height;
  const Eigen::Vector3d centre = start.translation() + Eigen::Vector3d(0, 0, h / 2);
  auto plan = plan_grasp(b.ik, b.in_base(centre), b.state().q, b.config);
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  Task grasp(plan.steps, b.sim.kinematics(), b.config);
  b.run(grasp);
  ASSERT_TRUE(grasp.done());
  ASSERT_EQ(grasp.error(), TaskError::kOk) << grasp.message() << " in " << grasp.phase();
  const auto lifted = b.jar(0);
  EXPECT_GT(lifted.translation().z(), start.translation().z() + 0.08) << "lifted";
  std::cout << "forces " << b.state().left_force << " N, " << b.state().right_force << " N\n";

  plan = plan_place(b.ik, b.in_base(start.translation()), h / 2, b.state().q, b.config);
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  Task place(plan.steps, b.sim.kinematics(), b.config);
  b.run(place);
  ASSERT_EQ(place.error(), TaskError::kOk) << place.message() << " in " << place.phase();
  for (int i = 0; i < 100; ++i) b.sim.step(0.01);  // let it settle
  const auto end = b.jar(0);
  std::cout << "put back " << 1e3 * (end.translation() - start.translation()).norm() << " mm from where it was, tilted "
            << tilt(end) * 180 / M_PI << " degrees\n";
  EXPECT_LT(tilt(end), 5 * M_PI / 180) << "upright";
  EXPECT_LT((end.translation() - start.translation()).head<2>().norm(), 0.02);
  EXPECT_NEAR(end.translation().z(), start.translation().z(), 0.005) << "standing on the counter";
}

// The open fingers straddle the jar with no room to spare: the approach
// onto it goes through IK solutions on the straight line, so that even
// half-way between two of them (where the arm moves in joint space) the
// grasp point stays within 3 mm of the line. One joint-space move from the
// pre-grasp pose strays further.
TEST(ManipulationTask, TheApproachOntoTheJarKeepsToAStraightLine) {
  Bench b;
  const double h = b.sim.world().jars[0].height;
  const Eigen::Vector3d centre = b.in_base(b.jar(0).translation() + Eigen::Vector3d(0, 0, h / 2));
  const auto plan = plan_grasp(b.ik, centre, b.state().q, b.config);
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  std::vector<Eigen::VectorXd> path;  // pre-grasp, then each approach target
  for (const auto& s : plan.steps) {
    if (s.name == "pre-grasp") path = {s.target};
    if (s.name == "approach") path.push_back(s.target);
  }
  ASSERT_GE(path.size(), 4u) << "a pre-grasp pose and at least three steps of 3 cm";
  const Eigen::Vector3d a = b.ik.frame_pose(path.front()).translation(), z = b.ik.frame_pose(path.back()).translation();
  EXPECT_NEAR((z - centre).norm(), 0.0, 1e-3);
  auto off_line = [&](const Eigen::VectorXd& q) {
    const Eigen::Vector3d p = b.ik.frame_pose(q).translation();
    const Eigen::Vector3d d = (z - a).normalized();
    return ((p - a) - (p - a).dot(d) * d).norm();
  };
  double worst = 0;
  for (std::size_t i = 1; i < path.size(); ++i) worst = std::max(worst, off_line((path[i - 1] + path[i]) / 2));
  EXPECT_LT(worst, 0.003);
  std::cout << "FIGURE approach_off_line_mm " << 1000 * worst << " (one joint move: "
            << 1000 * off_line((path.front() + path.back()) / 2) << ")\n";
}

// The torso lifts at 0.07 m/s: a 10 cm lift or lowering made with it took
// 4.8 s at slow_scale, six times a mission. The arm alone makes them, along
// a line of IK solutions: one joint-space move of the arm swings the jar on
// an arc that dragged it on the worktop.
TEST(ManipulationTask, TheLiftAndTheLoweringAreTheArmsAlongAStraightLine) {
  Bench b;
  const auto& k = b.sim.kinematics();
  const auto torso = k.joint_index("torso_lift_joint");
  const double h = b.sim.world().jars[0].height;
  const Eigen::Vector3d base = b.jar(0).translation();
  // The targets of the steps named `name`, after the step named `before`.
  const auto path_of = [&](const Plan& plan, const std::string& before, const std::string& name) {
    std::vector<Eigen::VectorXd> path;
    for (const auto& s : plan.steps) {
      if (s.name == before) path = {s.target};
      if (s.name == name && !path.empty()) path.push_back(s.target);
    }
    return path;
  };
  const auto expect_vertical = [&](const std::vector<Eigen::VectorXd>& path, const char* what) {
    ASSERT_GE(path.size(), 4u) << what << ": at least three steps of 3 cm";
    const Eigen::Vector3d a = b.ik.frame_pose(path.front()).translation();
    double off = 0;
    for (std::size_t i = 0; i < path.size(); ++i) {
      EXPECT_EQ(path[i][torso], path.front()[torso]) << what << ", step " << i;
      if (i == 0) continue;
      const Eigen::Vector3d p = b.ik.frame_pose((path[i - 1] + path[i]) / 2).translation();
      off = std::max(off, (p - a).head<2>().norm());
    }
    EXPECT_NEAR(std::abs(b.ik.frame_pose(path.back()).translation().z() - a.z()), b.config.lift, 1e-3) << what;
    EXPECT_LT(off, 0.003) << what << ": the fingers stay over where they started";
    std::cout << "FIGURE " << what << "_off_vertical_mm " << 1000 * off << "\n";
  };
  const auto grasp = plan_grasp(b.ik, b.in_base(base + Eigen::Vector3d(0, 0, h / 2)), b.state().q, b.config);
  ASSERT_EQ(grasp.error, TaskError::kOk) << grasp.message;
  expect_vertical(path_of(grasp, "approach", "lift"), "lift");
  const auto place = plan_place(b.ik, b.in_base(base), h / 2, b.state().q, b.config);
  ASSERT_EQ(place.error, TaskError::kOk) << place.message;
  expect_vertical(path_of(place, "above the place", "lower"), "lowering");
}

// A solve that restarts lands on another branch of the arm's IK: a line
// through such a pair of solutions swept the open fingers through the jar
// just let go (level 1, seed 18: a place 1 m out). Over seeded grasps and
// places round the robot, near and at the edge of its reach, no slow move
// of a plan strays from its line by more than line_tolerance, anywhere
// between its ends.
TEST(ManipulationTask, NoSlowMoveOfAGraspOrAPlaceStraysFromItsLine) {
  Bench b;
  const double h = b.sim.world().jars[0].height;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> out(0.45, 1.0), side(-1.2, 1.2), up(0.6, 1.0);
  int plans = 0, pieces = 0;
  double worst = 0;
  const auto check = [&](const Plan& plan) {
    ++plans;
    const Eigen::VectorXd* last = nullptr;
    for (const auto& s : plan.steps) {
      if (s.kind != Step::Kind::kMove) continue;
      if (s.fine && last) {
        const Eigen::Vector3d a = b.ik.frame_pose(*last).translation(), z = b.ik.frame_pose(s.target).translation();
        for (double f = 0.1; f < 0.95; f += 0.1) {
          const Eigen::Vector3d p = b.ik.frame_pose(*last + (s.target - *last) * f).translation();
          const double t = std::clamp((p - a).dot(z - a) / std::max(1e-12, (z - a).squaredNorm()), 0.0, 1.0);
          worst = std::max(worst, (p - (a + (z - a) * t)).norm());
        }
        ++pieces;
      }
      last = &s.target;
    }
  };
  for (int i = 0; i < 40; ++i) {
    const double r = out(rng), phi = side(rng);
    const Eigen::Vector3d centre(r * std::cos(phi), r * std::sin(phi), up(rng));  // base_link
    const auto grasp = plan_grasp(b.ik, centre, b.state().q, b.config);
    if (grasp.error == TaskError::kOk) check(grasp);
    const auto place = plan_place(b.ik, centre - Eigen::Vector3d(0, 0, h / 2), h / 2, b.state().q, b.config);
    if (place.error == TaskError::kOk) check(place);
  }
  std::cout << "FIGURE slow_moves_off_line_mm " << 1000 * worst << " over " << pieces << " moves of " << plans
            << " plans\n";
  EXPECT_GE(plans, 40) << "most targets are within reach";
  EXPECT_LT(worst, b.config.line_tolerance + 1e-3);
}

TEST(ManipulationTask, AGraspOnEmptyAirFailsWithTheForces) {
  Bench b;
  // 20 cm to the jar's left: nothing there.
  const Eigen::Vector3d air = b.jar(0).translation() + Eigen::Vector3d(0, 0.2, 0.06);
  auto plan = plan_grasp(b.ik, b.in_base(air), b.state().q, b.config);
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  Task grasp(plan.steps, b.sim.kinematics(), b.config);
  b.run(grasp);
  ASSERT_TRUE(grasp.done());
  EXPECT_EQ(grasp.error(), TaskError::kGraspFailed) << grasp.message();
  EXPECT_NE(grasp.message().find("0.0 N"), std::string::npos) << grasp.message();
}

TEST(ManipulationTask, ATargetOutOfReachAndAnUnknownPoseAreSaidSo) {
  Bench b;
  const auto far = plan_grasp(b.ik, {3.0, 0, 0.8}, b.state().q, b.config);
  EXPECT_EQ(far.error, TaskError::kUnreachable);
  EXPECT_NE(far.message.find("pre-grasp"), std::string::npos) << far.message;
  EXPECT_EQ(plan_named_pose(b.sim.kinematics(), "dance", b.state().q, b.config).error, TaskError::kUnknownPose);
}

TEST(ManipulationTask, ANamedPoseIsReachedWithinTheJointTolerance) {
  Bench b;
  auto plan = plan_named_pose(b.sim.kinematics(), "tucked", b.state().q, b.config);
  ASSERT_EQ(plan.error, TaskError::kOk);
  Task t(plan.steps, b.sim.kinematics(), b.config);
  b.run(t);
  EXPECT_EQ(t.error(), TaskError::kOk) << t.message();
  const auto& k = b.sim.kinematics();
  const auto target = k.with_pose("tucked", k.neutral());
  for (const char* j : {"torso_lift_joint", "arm_1_joint", "arm_4_joint"})
    EXPECT_NEAR(b.state().q[k.joint_index(j)], target[k.joint_index(j)], b.config.joint_tolerance) << j;
}

/// What the lidar of a real robot would have mapped: every fixture that
/// crosses the scan plane (z = 0.095 m), walls, plinths, table and chair
/// legs, as occupied cells of a 2.5 cm grid over the room.
struct LidarMap {
  explicit LidarMap(const sim::World& w)
      : info(grid::covering(w.min, w.max, 0.025)),
        cells(info.size(), 0) {
    for (const auto& f : w.fixtures) {
      const double z = f.pose.translation().z();
      if (std::abs(z - 0.095) > f.size.z() / 2) continue;
      const Eigen::Isometry3d inv = f.pose.inverse();
      for (std::size_t i = 0; i < cells.size(); ++i) {
        const Eigen::Vector2d c = info.centre(info.cell(static_cast<int>(i)));
        const Eigen::Vector3d local = inv * Eigen::Vector3d(c.x(), c.y(), 0.095);
        if (std::abs(local.x()) <= f.size.x() / 2 && std::abs(local.y()) <= f.size.y() / 2) cells[i] = 100;
      }
    }
  }
  grid::GridInfo info;
  std::vector<std::int8_t> cells;
};

/// The contacts of robot links with anything but `except`, for messages.
std::vector<std::string> touches(const sim::Simulation& sim, std::size_t from, const std::string& except) {
  std::vector<std::string> out;
  for (std::size_t i = from; i < sim.contacts().size(); ++i) {
    const auto& c = sim.contacts()[i];
    if (c.other == except) continue;
    out.push_back(fmt::format("{} touched {} at ({:.2f}, {:.2f}, {:.2f}) at {:.1f} s", c.robot_part, c.other,
                              c.where.x(), c.where.y(), c.where.z(), c.time_s));
  }
  return out;
}

TEST(ManipulationTask, TheStockGraspPlannedInTheKnownSceneTouchesNothingButTheJar) {
  Bench b;
  const auto& world = b.sim.world();
  const auto& honey = world.jars[0];
  const LidarMap map(world);
  // What the robot knows: the places file, the lidar map, the other jars
  // and the boxes (as perception would report them) but not the target.
  std::vector<SceneObject> objects;
  for (std::size_t i = 1; i < world.jars.size(); ++i)
    objects.push_back({world.jars[i].label, world.jars[i].base.head<2>(), world.jars[i].radius,
                       world.jars[i].base.z() + world.jars[i].height});
  for (const auto& box : world.boxes)
    objects.push_back({box.name, box.base.head<2>(), box.size.head<2>().norm() / 2, box.base.z() + box.size.z()});
  const ArmScene scene(places::load_places(places::default_places_file()), map.info, map.cells, objects);
  const ArmModel model(b.sim.kinematics());
  const auto& p = b.sim.base_pose();
  const ArmChecker checker(model, scene, {p.x, p.y, p.yaw});
  const MotionChecks checks{checker};

  const auto start = b.jar(0);
  const Eigen::Vector3d centre = start.translation() + Eigen::Vector3d(0, 0, honey.height / 2);
  const auto t0 = std::chrono::steady_clock::now();
  auto plan = plan_grasp(b.ik, b.in_base(centre), b.state().q, b.config, &checks);
  const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  std::cout << fmt::format("plan_grasp with checks: {:.2f} ms, cost {:.2f}, {} steps{}\n", ms, plan.cost,
                           plan.steps.size(), plan.replanned.empty() ? "" : ", " + plan.replanned.front());
  Task grasp(plan.steps, b.sim.kinematics(), b.config);
  b.run(grasp);
  ASSERT_EQ(grasp.error(), TaskError::kOk) << grasp.message() << " in " << grasp.phase();
  EXPECT_GT(b.jar(0).translation().z(), start.translation().z() + 0.08) << "lifted";

  // Carrying it to the tucked pose and back down, the jar is in the check.
  const ArmChecker carrying = checker.holding(HeldObject{honey.radius, honey.height});
  const MotionChecks carry{carrying};
  plan = plan_named_pose(b.sim.kinematics(), "tucked", b.state().q, b.config, &carry);
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  Task tuck(plan.steps, b.sim.kinematics(), b.config);
  b.run(tuck);
  ASSERT_EQ(tuck.error(), TaskError::kOk) << tuck.message();
  plan = plan_place(b.ik, b.in_base(start.translation()), honey.height / 2, b.state().q, b.config, &carry);
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  Task place(plan.steps, b.sim.kinematics(), b.config);
  b.run(place);
  ASSERT_EQ(place.error(), TaskError::kOk) << place.message() << " in " << place.phase();
  plan = plan_named_pose(b.sim.kinematics(), "tucked", b.state().q, b.config, &checks);
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  Task back(plan.steps, b.sim.kinematics(), b.config);
  b.run(back);
  ASSERT_EQ(back.error(), TaskError::kOk) << back.message();

  const auto touched = touches(b.sim, 0, honey.name);
  for (const auto& t : touched) ADD_FAILURE() << t;
  EXPECT_TRUE(touched.empty());
}

// A grasp stopped on its way in (its client died, or cancelled it) leaves
// the fingers round the jar: a tuck from there swept a finger into it
// (the tree killed mid-grasp). Its way out goes back as it came.
TEST(ManipulationTask, AGraspStoppedOnItsWayInBacksOutTheWayItCameAndTheTuckAfterTouchesNothing) {
  for (const std::string stop_in : {"approach", "close"}) {
    SCOPED_TRACE("stopped in " + stop_in);
    Bench b;
    const auto& honey = b.sim.world().jars[0];
    const LidarMap map(b.sim.world());
    const ArmScene scene(places::load_places(places::default_places_file()), map.info, map.cells,
                         {{honey.label, honey.base.head<2>(), honey.radius, honey.base.z() + honey.height}});
    const ArmModel model(b.sim.kinematics());
    const auto& p = b.sim.base_pose();
    const ArmChecker checker(model, scene, {p.x, p.y, p.yaw});
    const MotionChecks checks{checker};
    const auto start = b.jar(0);
    const Eigen::Vector3d centre = start.translation() + Eigen::Vector3d(0, 0, honey.height / 2);
    // The grasp's own checks leave the jar out of the scene, as the service does.
    const ArmScene without(places::load_places(places::default_places_file()), map.info, map.cells, {});
    const ArmChecker grasp_checker(model, without, {p.x, p.y, p.yaw});
    MotionChecks grasp_checks{grasp_checker};
    grasp_checks.target = SceneObject{honey.label, honey.base.head<2>(), honey.radius, honey.base.z() + honey.height};
    const auto plan = plan_grasp(b.ik, b.in_base(centre), b.state().q, b.config, &grasp_checks);
    ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
    Eigen::VectorXd pre_grasp;
    for (const auto& s : plan.steps)
      if (s.name == "pre-grasp") pre_grasp = s.target;
    ASSERT_GT(pre_grasp.size(), 0);

    Task grasp(plan.steps, b.sim.kinematics(), b.config);
    std::optional<double> entered;
    b.run(grasp, 40, [&] {
      if (grasp.phase() == stop_in && !entered) entered = b.sim.time();
      return entered && b.sim.time() > *entered + 0.3;
    });
    ASSERT_FALSE(grasp.done()) << grasp.message();
    ASSERT_EQ(grasp.phase(), stop_in);
    const auto out = grasp.way_out();
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out.front().kind == Step::Kind::kGripper, stop_in == "close") << "the fingers open first once closing";
    ASSERT_EQ(out.back().kind, Step::Kind::kMove);
    EXPECT_TRUE(out.back().target.isApprox(pre_grasp)) << "back to the pre-grasp pose";
    for (const auto& s : out) EXPECT_EQ(s.leave, Step::Leave::kOn) << s.name;

    Task back(out, b.sim.kinematics(), b.config);
    b.run(back);
    ASSERT_EQ(back.error(), TaskError::kOk) << back.message();
    const auto tuck = plan_named_pose(b.sim.kinematics(), "tucked", b.state().q, b.config, &checks);
    ASSERT_EQ(tuck.error, TaskError::kOk) << tuck.message;
    Task tucking(tuck.steps, b.sim.kinematics(), b.config);
    b.run(tucking);
    ASSERT_EQ(tucking.error(), TaskError::kOk) << tucking.message();

    const auto touched = touches(b.sim, 0, "");
    for (const auto& t : touched) ADD_FAILURE() << t;
    EXPECT_LT((b.jar(0).translation() - start.translation()).norm(), 0.005) << "the jar stays where it stood";
  }
}

TEST(ManipulationTask, AFinishedTaskOrOneStoppedAwayFromAnyJarHasNoWayOut) {
  Bench b;
  const auto& honey = b.sim.world().jars[0];
  const Eigen::Vector3d stood = b.jar(0).translation();
  const auto plan = plan_grasp(b.ik, b.in_base(stood + Eigen::Vector3d(0, 0, honey.height / 2)), b.state().q, b.config);
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  Task grasp(plan.steps, b.sim.kinematics(), b.config);
  b.run(grasp, 40, [&] { return grasp.phase() == "pre-grasp"; });
  EXPECT_TRUE(grasp.way_out().empty()) << "on the way to the pre-grasp pose it stops where it is";
  b.run(grasp, 40, [&] { return grasp.phase() == "lift"; });
  EXPECT_TRUE(grasp.way_out().empty()) << "the jar in the hand, lifting: it stays there";
  b.run(grasp);
  ASSERT_EQ(grasp.error(), TaskError::kOk) << grasp.message();
  EXPECT_TRUE(grasp.way_out().empty());

  // A place stopped after it let go goes on along its retreat.
  const auto place = plan_place(b.ik, b.in_base(stood), honey.height / 2,
                                b.state().q, b.config);
  ASSERT_EQ(place.error, TaskError::kOk) << place.message;
  Task placing(place.steps, b.sim.kinematics(), b.config);
  b.run(placing, 40, [&] { return placing.phase() == "retreat"; });
  const auto out = placing.way_out();
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.back().name, "retreat");
  EXPECT_TRUE(out.back().target.isApprox(place.steps.back().target)) << "to the retreat's end";
}

TEST(ManipulationTask, ANamedPoseThatWouldTouchIsRefusedUnlessTheArmIsThereAlready) {
  const robot::Kinematics k(robot::load_robot(robot::default_robot_file()));
  const ArmModel model(k);
  const Eigen::VectorXd tucked = k.with_pose("tucked", k.neutral());
  // A post right where the tucked elbow is, the base at the origin.
  const Eigen::Vector3d elbow =
      k.base_link_in_world(0, 0, 0) * k.link_poses(tucked)[static_cast<std::size_t>(k.link_index("arm_4_link"))].translation();
  const ArmScene scene(places::load_places(places::default_places_file()), {}, {},
                       {{"a post", elbow.head<2>(), 0.03, 2.0}});
  const ArmChecker checker(model, scene, {0, 0, 0});
  const MotionChecks checks{checker};
  TaskConfig c;
  const auto from_neutral = plan_named_pose(k, "tucked", k.neutral(), c, &checks);
  EXPECT_EQ(from_neutral.error, TaskError::kUnreachable);
  EXPECT_NE(from_neutral.message.find("a post"), std::string::npos) << from_neutral.message;
  EXPECT_EQ(plan_named_pose(k, "tucked", tucked, c, &checks).error, TaskError::kOk) << "nothing moves";
}

TEST(ManipulationTask, ACandidateBasePoseIsRatedWithTheSamePlanEveryTime) {
  Bench b;
  const auto& honey = b.sim.world().jars[0];
  const ArmScene scene(places::load_places(places::default_places_file()), {}, {}, {});
  const ArmModel model(b.sim.kinematics());
  const auto& p = b.sim.base_pose();
  const Eigen::Vector3d centre = b.jar(0).translation() + Eigen::Vector3d(0, 0, honey.height / 2);
  const auto q = b.state().q;
  const auto first = plan_grasp_from(b.ik, model, scene, {p.x, p.y, p.yaw}, centre, HeldObject{}, q, b.config);
  const auto again = plan_grasp_from(b.ik, model, scene, {p.x, p.y, p.yaw}, centre, HeldObject{}, q, b.config);
  ASSERT_EQ(first.error, TaskError::kOk) << first.message;
  ASSERT_EQ(first.steps.size(), again.steps.size());
  for (std::size_t i = 0; i < first.steps.size(); ++i) EXPECT_EQ(first.steps[i].target, again.steps[i].target) << i;
  EXPECT_EQ(first.cost, again.cost);
  EXPECT_GT(first.cost, 0.5);
  EXPECT_LT(first.planning_seconds, 0.05);
  // Two metres back the jar is out of reach.
  EXPECT_EQ(plan_grasp_from(b.ik, model, scene, {p.x - 2, p.y, p.yaw}, centre, HeldObject{}, q, b.config).error,
            TaskError::kUnreachable);
}

TEST(ManipulationTask, AGraspWhoseGripperWouldDipIntoTheWorktopIsUnreachableAndSaysWhere) {
  Bench b;
  const ArmScene scene(places::load_places(places::default_places_file()), {}, {}, {});
  const ArmModel model(b.sim.kinematics());
  const auto& p = b.sim.base_pose();
  const ArmChecker checker(model, scene, {p.x, p.y, p.yaw});
  const MotionChecks checks{checker};
  // A grasp point 1.5 cm above the worktop: the fingers, pointing down,
  // would be in it.
  const Eigen::Vector3d low = b.jar(0).translation() + Eigen::Vector3d(0, 0, 0.015);
  const auto plan = plan_grasp(b.ik, b.in_base(low), b.state().q, b.config, &checks);
  EXPECT_EQ(plan.error, TaskError::kUnreachable);
  EXPECT_NE(plan.message.find("east_counter"), std::string::npos) << plan.message;
  // The seeds' commonest reason, how many of them met it, and how many were
  // tried: 32 for each turn of the approach that got past the start's own solve.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(plan.message, m, std::regex(R"(\((\d+) of (\d+) IK solutions tried\))")))
      << plan.message;
  EXPECT_GE(std::stoi(m[2]), 32) << plan.message;
  EXPECT_GT(std::stoi(m[1]), 16) << plan.message;
  // Unchecked, the same request has a plan.
  EXPECT_EQ(plan_grasp(b.ik, b.in_base(low), b.state().q, b.config).error, TaskError::kOk);
}

TEST(ManipulationTask, TheWayToThePreGraspIsCheckedAgainstTheJarToGrasp) {
  Bench b;
  const ArmScene scene(places::load_places(places::default_places_file()), {}, {}, {});
  const ArmModel model(b.sim.kinematics());
  const auto& p = b.sim.base_pose();
  const ArmChecker checker(model, scene, {p.x, p.y, p.yaw});
  const auto& honey = b.sim.world().jars[0];
  const Eigen::Vector3d centre = b.jar(0).translation() + Eigen::Vector3d(0, 0, honey.height / 2);
  MotionChecks checks{checker};
  // The jar where it is: the pre-grasp pose and the way there clear it.
  checks.target = SceneObject{"honey", centre.head<2>(), honey.radius, centre.z() + honey.height / 2};
  const auto plan = plan_grasp(b.ik, b.in_base(centre), b.state().q, b.config, &checks);
  ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
  // A jar as wide as the pre-grasp's reach back from its centre: the fingers
  // there would be in it, and the plan says so.
  checks.target->radius = b.config.pre_grasp_distance;
  const auto refused = plan_grasp(b.ik, b.in_base(centre), b.state().q, b.config, &checks);
  EXPECT_EQ(refused.error, TaskError::kUnreachable);
  EXPECT_NE(refused.message.find("the pre-grasp pose: "), std::string::npos) << refused.message;
  EXPECT_NE(refused.message.find("honey"), std::string::npos) << refused.message;
  // Without it, only the scene counts.
  checks.target.reset();
  EXPECT_EQ(plan_grasp(b.ik, b.in_base(centre), b.state().q, b.config, &checks).error, TaskError::kOk);
}

// A box stands 1 cm behind the jar, a little to one side (as cereal_yellow
// stood 1.2 cm behind jam_red in level 1, seed 2). The robot holds a jar's
// axis at hold_frame, 1.5 cm out from the pads' middle, so the pads reach
// 1 cm past the axis: the grasp touches nothing but the jar. Held at the
// pads' middle (grasp_frame), they would reach 2.5 cm past it, into the
// margin round the box, and the grasp is refused.
TEST(ManipulationTask, AJarCloseInFrontOfABoxIsGraspedWithTheFingertipsShortOfTheBox) {
  auto w = Bench::world();
  const auto& jar = w.jars[0];
  w.boxes.push_back({"cereal_behind", {0.08, 0.20, 0.30}, 1.0, {0.2, 0.5, 0.9},
                     jar.base + Eigen::Vector3d(jar.radius + 0.01 + 0.04, 0.02, 0), 0.0});
  Bench b(w);
  const auto& honey = b.sim.world().jars[0];
  const auto& box = b.sim.world().boxes.back();
  const Eigen::Vector3d centre = b.jar(0).translation() + Eigen::Vector3d(0, 0, honey.height / 2);
  // The box as perception reports it: a column of half its thickness
  // (manipulation.yaml's box_radius) round its centre, up to its top; with
  // the margin the behaviour tree checks a stand-point with (the service's
  // 3 cm and 1.5 cm for where the base stops).
  SceneConfig margins;
  margins.margin += 0.015;
  const ArmScene scene(places::load_places(places::default_places_file()), {}, {},
                       {{box.name, box.base.head<2>(), 0.04, box.base.z() + box.size.z()}}, margins);
  const auto& p = b.sim.base_pose();
  const ArmModel model(b.sim.kinematics());
  const ArmChecker checker(model, scene, {p.x, p.y, p.yaw});
  const MotionChecks checks{checker};

  IkConfig at_pads;
  at_pads.frame = "grasp_frame";
  ArmModelConfig held_at_pads;
  held_at_pads.hold_frame = "grasp_frame";
  const IkSolver ik_at_pads(b.sim.kinematics(), at_pads);
  const ArmModel model_at_pads(b.sim.kinematics(), held_at_pads);
  const ArmChecker checker_at_pads(model_at_pads, scene, {p.x, p.y, p.yaw});
  const MotionChecks checks_at_pads{checker_at_pads};
  const auto refused = plan_grasp(ik_at_pads, b.in_base(centre), b.state().q, b.config, &checks_at_pads);
  EXPECT_EQ(refused.error, TaskError::kUnreachable);
  EXPECT_NE(refused.message.find("finger_link would touch cereal_behind"), std::string::npos) << refused.message;

  ASSERT_NO_FATAL_FAILURE(b.grasp(plan_grasp(b.ik, b.in_base(centre), b.state().q, b.config, &checks)));
  const auto touched = touches(b.sim, 0, honey.name);
  for (const auto& t : touched) ADD_FAILURE() << t;
  EXPECT_TRUE(touched.empty());
}

// A jar is round: a grasp straight from the base whose finger would touch
// a thin bottle standing beside the jar is turned round the jar instead,
// and that grasp lifts the jar in the simulator.
TEST(ManipulationTask, AGraspWhoseFingerWouldTouchABottleBesideTheJarTurnsRoundTheJar) {
  Bench b;
  const auto& honey = b.sim.world().jars[0];
  const Eigen::Vector3d centre = b.jar(0).translation() + Eigen::Vector3d(0, 0, honey.height / 2);
  // 9 cm from the jar's axis, 1.1 rad round from straight behind it (the
  // robot stands on the jar's -x side): by the left finger.
  const Eigen::Vector2d bottle = centre.head<2>() + 0.09 * Eigen::Vector2d(std::cos(1.1), std::sin(1.1));
  const ArmScene scene(places::load_places(places::default_places_file()), {}, {},
                       {{"a bottle", bottle, 0.01, centre.z() + 0.2}});
  const ArmModel model(b.sim.kinematics());
  const auto& p = b.sim.base_pose();
  const ArmChecker checker(model, scene, {p.x, p.y, p.yaw});
  const MotionChecks checks{checker};

  TaskConfig straight = b.config;
  straight.approach_turns = 0;
  const auto refused = plan_grasp(b.ik, b.in_base(centre), b.state().q, straight, &checks);
  EXPECT_EQ(refused.error, TaskError::kUnreachable);
  EXPECT_NE(refused.message.find("finger_link would touch a bottle"), std::string::npos) << refused.message;

  ASSERT_GT(b.config.approach_turns, 0);
  ASSERT_NO_FATAL_FAILURE(b.grasp(plan_grasp(b.ik, b.in_base(centre), b.state().q, b.config, &checks)));
  // The fingers closed across a turned approach: the gripper's x axis, level,
  // points at the jar from aside of the straight line from the base.
  const Eigen::Vector3d x = b.sim.kinematics().pose("grasp_frame", b.state().q).linear().col(0);
  const Eigen::Vector3d to_jar = b.in_base(centre);
  const double turn = std::atan2(x.y(), x.x()) - std::atan2(to_jar.y(), to_jar.x());
  EXPECT_GT(std::abs(turn), 0.5 * b.config.approach_turn) << turn;
}
// A jar grasped past another in front of it (level 1, seed 16): lifted the
// usual 10 cm, its base is 1.5 cm below the other's top, and the base's
// back-up after the grasp (the behaviour tree's) drags it through that jar.
// The plan checks the lifted arm and jar along the back-up and lifts
// higher; in the simulator the grasp and the back-up touch nothing else.
TEST(ManipulationTask, AJarGraspedPastAnotherIsLiftedClearOfItForTheBackUp) {
  // Where they stood in that run, from the honey jar: jam_purple 19 cm in
  // front of it and to the right, the base where the stand-point search put it.
  auto w = Bench::world();
  const Eigen::Vector3d honey_base = w.jars[0].base;
  w.jars[2].base = honey_base + Eigen::Vector3d(-0.138, -0.131, 0);
  w.robot_start = {honey_base.x() - 0.824, honey_base.y() - 0.224, 0.51};
  const auto& honey = w.jars[0];
  const auto& jam = w.jars[2];
  const ArmScene scene(places::load_places(places::default_places_file()), {}, {},
                       {{jam.label, jam.base.head<2>(), jam.radius, jam.base.z() + jam.height}});
  const ArmModel model(robot::Kinematics(robot::load_robot(robot::default_robot_file())));
  const ArmChecker checker(model, scene, {w.robot_start.x, w.robot_start.y, w.robot_start.yaw});
  MotionChecks unchecked{checker}, checks{checker};
  checks.grasped = HeldObject{honey.radius, honey.height, TaskConfig{}.grasp_pitch};

  // Plans the grasp with `checks` and `config`, grasps, backs the base up;
  // the jar's lift, and what else the robot touched.
  const auto grasp_and_back_up = [&](const MotionChecks& with, const TaskConfig& config, double& lift,
                                     std::vector<std::string>& touched) {
    Bench b(w);
    const auto start = b.jar(0);
    const Eigen::Vector3d centre = start.translation() + Eigen::Vector3d(0, 0, honey.height / 2);
    const auto plan = plan_grasp(b.ik, b.in_base(centre), b.state().q, config, &with);
    ASSERT_EQ(plan.error, TaskError::kOk) << plan.message;
    Task grasp(plan.steps, b.sim.kinematics(), config);
    b.run(grasp);
    ASSERT_EQ(grasp.error(), TaskError::kOk) << grasp.message() << " in " << grasp.phase();
    lift = b.jar(0).translation().z() - start.translation().z();
    const Eigen::Vector2d from(b.sim.base_pose().x, b.sim.base_pose().y);
    while ((Eigen::Vector2d(b.sim.base_pose().x, b.sim.base_pose().y) - from).norm() < config.back_up) {
      ASSERT_FALSE(b.sim.command_wheels(-2.0, -2.0).has_value());
      b.sim.step(0.01);
    }
    ASSERT_FALSE(b.sim.command_wheels(0, 0).has_value());
    for (int i = 0; i < 100; ++i) b.sim.step(0.01);
    EXPECT_GT(b.jar(0).translation().z(), start.translation().z() + 0.08) << "still held";
    touched = touches(b.sim, 0, honey.name);
  };
  const TaskConfig config;
  double lift = 0;
  std::vector<std::string> touched;
  grasp_and_back_up(unchecked, config, lift, touched);
  EXPECT_NEAR(lift, config.lift, 0.01);
  ASSERT_FALSE(touched.empty()) << "without the check, the lifted jar meets jam_purple";
  EXPECT_NE(touched.front().find(jam.name), std::string::npos) << touched.front();

  TaskConfig low = config;
  low.lift_max = low.lift;
  Bench b(w);
  const Eigen::Vector3d centre = b.jar(0).translation() + Eigen::Vector3d(0, 0, honey.height / 2);
  EXPECT_EQ(plan_grasp(b.ik, b.in_base(centre), b.state().q, low, &checks).error, TaskError::kUnreachable)
      << "no lift of 10 cm clears jam_purple";

  grasp_and_back_up(checks, config, lift, touched);
  EXPECT_GT(lift, config.lift + 0.02) << "lifted higher than the usual lift";
  for (const auto& t : touched) ADD_FAILURE() << t;
  EXPECT_TRUE(touched.empty());
}
}  // namespace
}  // namespace tiago::manipulation
