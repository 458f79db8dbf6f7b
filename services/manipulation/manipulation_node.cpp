#include "services/manipulation/manipulation_node.hpp"

#include "common/config.hpp"
#include "common/dds/conversions.hpp"
#include "common/dds/sim_clock.hpp"
#include "common/logging.hpp"
#include "common/robot/robot_description.hpp"

#include <fmt/ranges.h>

#include <algorithm>

namespace tiago::manipulation {

namespace Code = tiago_msgs::msg::ErrorCode_Constants;
namespace Action = tiago_msgs::msg::ManipulateGoal_Constants;
using dds::Qos;

template <class V> void ManipulationConfig::visit(V& v) {
  v("joint_tolerance", task.joint_tolerance, config::Range{1e-4, 0.2});
  v("fine_tolerance", task.fine_tolerance, config::Range{1e-4, 0.2});
  v("speed_scale", task.speed_scale, config::Range{0.01, 1});
  v("slow_scale", task.slow_scale, config::Range{0.01, 1});
  v("move_timeout", task.move_timeout, config::GreaterThan{0});
  v("grasp_force", task.grasp_force, config::Range{0, 16});
  v("force_threshold", task.force_threshold, config::Range{0, 16});
  v("closed_below", task.closed_below, config::Range{0, 0.045});
  v("close_time", task.close_time, config::GreaterThan{0});
  v("pre_grasp_distance", task.pre_grasp_distance, config::Range{0, 0.5});
  v("grasp_pitch", task.grasp_pitch, config::Range{-1.0, 1.0});
  v("lift", task.lift, config::Range{0, 0.5});
  v("back_up", task.back_up, config::Range{0, 1.0});
  v("lift_step", task.lift_step, config::Range{0.01, 0.5});
  v("lift_max", task.lift_max, config::Range{0, 0.5});
  v("place_above", task.place_above, config::Range{0, 0.1});
  v("line_spacing", task.line_spacing, config::Range{0.005, 0.2});
  v("line_tolerance", task.line_tolerance, config::Range{1e-4, 0.05});
  v("approach_turn", task.approach_turn, config::Range{0, 1.0});
  v("approach_turns", task.approach_turns, config::Range{0, 8});
  v("jar_height", jar_height, config::GreaterThan{0});
  v("robot", robot);
  v("lockstep", lockstep);
  v("places", places);
  v("check_motions", check_motions);
  v("use_height_map", use_height_map);
  v("margin", scene.margin, config::Range{0, 0.2});
  v("surface_margin", scene.surface_margin, config::Range{0, 0.1});
  v("seen_margin", scene.seen_margin, config::Range{0, 0.1});
  v("unknown_height", scene.unknown_height, config::Range{0.1, 3.0});
  v("close_gaps", scene.close_gaps, config::Range{0, 1.0});
  v("fill_groups_up_to", scene.fill_groups_up_to, config::Range{0, 2.0});
  v("occupied_threshold", scene.occupied_threshold, config::Range{1, 100});
  v("plan_iterations", planner.max_iterations, config::Range{1, 1000000});
  v("plan_time_limit", planner.time_limit_s, config::Range{0.01, 60});
  v("ik_candidates", ik_candidates, config::Range{1, 100});
  v("jar_radius", jar_radius, config::GreaterThan{0});
  v("box_radius", box_radius, config::GreaterThan{0});
  v("box_height", box_height, config::GreaterThan{0});
  v("target_match", target_match, config::GreaterThan{0});
}

ManipulationConfig load_manipulation_config(const std::string& path) { return config::load<ManipulationConfig>(path); }

/// The request being served.
struct ManipulationNode::Active {
  tiago_msgs::msg::ManipulateGoal goal;
  std::string id;
  std::optional<Task> task;
  std::string last_phase;
  std::string target_label;  ///< the detection a grasp takes
  bool leaving{false};       ///< cancelled, its task now the way out of where it stopped
};

namespace {

std::uint16_t code_of(TaskError e) {
  switch (e) {
    case TaskError::kOk: return Code::OK;
    case TaskError::kUnreachable: return Code::MANIP_UNREACHABLE;
    case TaskError::kGraspFailed: return Code::MANIP_GRASP_FAILED;
    case TaskError::kDropped: return Code::MANIP_DROPPED;
    case TaskError::kTimeout: return Code::TIMEOUT;
    case TaskError::kUnknownPose: return Code::MANIP_UNKNOWN_POSE;
    case TaskError::kInvalid: return Code::INVALID_GOAL;
  }
  return Code::INTERNAL;
}

}  // namespace

ManipulationNode::ManipulationNode(dds::Node& node, const ManipulationConfig& config)
    : config_(config),
      kinematics_(robot::load_robot(config.robot.empty() ? robot::default_robot_file()
                                                         : std::filesystem::path(config.robot))),
      ik_(kinematics_),
      places_(places::load_places(config.places.empty() ? places::default_places_file()
                                                       : std::filesystem::path(config.places))),
      arm_model_(kinematics_) {
  joints_pub_ = node.publisher<tiago_msgs::msg::JointCommand>("cmd/joints", Qos::reliable());
  gripper_pub_ = node.publisher<tiago_msgs::msg::GripperCommand>("cmd/gripper", Qos::reliable());
  joints_ = node.latest<sensor_msgs::msg::JointState>("joint_states", Qos::sensor());
  gripper_ = node.latest<tiago_msgs::msg::GripperState>("gripper/state", Qos::reliable(5));
  pose_source_ = std::make_unique<dds::PoseSource>(node, kinematics_.description());
  // Eight stamps span dds::kSettled and a period (0.25 s, 0.5 s) of each.
  map_ = std::make_unique<dds::History<nav_msgs::msg::OccupancyGrid>>(node, "map", Qos::latched(), 8);
  detections_ = std::make_unique<dds::History<tiago_msgs::msg::Detections>>(node, "detections", Qos::latched(), 8);
  height_map_ = std::make_unique<dds::History<nav_msgs::msg::OccupancyGrid>>(node, "height_map", Qos::latched(), 8);
  lockstep_ = std::make_unique<dds::LockstepParticipant>(
      node, node.name(), [this](Nanos t) { on_tick(t); }, config.lockstep, [this] {
        return ready_ && joints_pub_->matched() > 0 && joints_->subscriber().matched() > 0 &&
               gripper_->subscriber().matched() > 0 && pose_source_->matched();
      });
  server_ = std::make_unique<dds::ManipulateLockstepServer>(node, "manipulate", *lockstep_);
  ready_ = true;
}

ManipulationNode::~ManipulationNode() {
  ready_ = false;
  lockstep_->stop();
  {
    std::lock_guard lock(mutex_);
    if (active_) finish_locked(Code::CANCELLED, "manipulation is stopping");
  }
  server_.reset();
  lockstep_.reset();
}

std::uint64_t ManipulationNode::goals_served() const {
  std::lock_guard lock(mutex_);
  return served_;
}

std::optional<ArmState> ManipulationNode::state_locked() const {
  const auto joints = joints_->get();
  const auto gripper = gripper_->get();
  if (!joints || !gripper) return std::nullopt;
  ArmState s;
  s.q = kinematics_.with_positions(joints->name(), joints->position(), kinematics_.neutral());
  s.left_finger = gripper->left_position();
  s.right_finger = gripper->right_position();
  s.left_force = gripper->left_force();
  s.right_force = gripper->right_force();
  return s;
}

void ManipulationNode::finish_locked(std::uint16_t code, const std::string& message) {
  tiago_msgs::msg::ManipulateResult r;
  r.goal_id(active_->goal.goal_id());
  r.error_code(code);
  r.message(message);
  if (const auto gripper = gripper_->get()) {
    r.left_force(gripper->left_force());
    r.right_force(gripper->right_force());
  }
  if (code == Code::OK) {
    const auto action = active_->goal.action();
    if (action == Action::GRASP) held_label_ = active_->target_label;
    if (action == Action::PLACE && !held_label_.empty()) carried_away_.push_back(held_label_);
    if (action == Action::PLACE || action == Action::RELEASE) held_label_.clear();
    if (action == Action::PLACE) {
      const auto& t = active_->goal.target();
      placed_.emplace_back(t.x(), t.y(), t.z());
    }
    log::info("manipulation: {} done: {}", active_->id, message);
  } else {
    log::warn("manipulation: {} ends: {}", active_->id, message);
  }
  server_->send_result(r);
  active_.reset();
  ++served_;
}

ArmScene ManipulationNode::scene_locked(Nanos t, const Eigen::Vector3d& target, std::uint8_t action, bool holding,
                                       const Eigen::Vector3d& grasp_point, std::string& target_label) const {
  grid::GridInfo info;
  std::vector<std::int8_t> cells;
  const auto map = map_->settled(t);
  const auto detections = detections_->settled(t);
  const auto height_map = height_map_->settled(t);
  if (map) {
    auto g = dds::from_msg(*map);
    info = g.info;
    cells = std::move(g.data);
  }
  std::vector<SceneObject> objects;
  if (detections) {
    // The jar being grasped is no obstacle, nor is any other track of it
    // (a jar that moved is a new track); the carried one is the held object.
    if (action == Action::GRASP && target_label.empty())
      for (const auto& d : detections->detections())
        if ((Eigen::Vector2d(d.position().x(), d.position().y()) - target.head<2>()).norm() < config_.target_match)
          target_label = d.label();
    for (const auto& d : detections->detections()) {
      const Eigen::Vector3d p(d.position().x(), d.position().y(), d.position().z());
      const bool box = d.object_class() == "cereal_box";
      const double half = (box ? config_.box_height : config_.jar_height) / 2;
      // Only what stands on a surface, as tiago_bt's choices see it: a track
      // made while a jar was carried stays where it was seen, in mid-air.
      if (!places_.standing_on(p, half)) continue;
      if (!target_label.empty() && d.label() == target_label) continue;
      // A jar placed before stays tracked where it was picked up (placed_ has it now).
      if (std::find(carried_away_.begin(), carried_away_.end(), d.label()) != carried_away_.end()) continue;
      if (holding && ((!held_label_.empty() && d.label() == held_label_) || (p - grasp_point).norm() < 0.15)) continue;
      if (action == Action::PLACE && (p.head<2>() - target.head<2>()).norm() < config_.target_match) continue;
      objects.push_back({d.label(), p.head<2>(), box ? config_.box_radius : config_.jar_radius, p.z() + half});
    }
  }
  // The jars let go here, which the camera may not have seen since (level
  // 1, seed 12: the tuck after a place swept a finger into the jar).
  for (const auto& p : placed_) {
    const bool target_there = (action == Action::GRASP || action == Action::PLACE) &&
                              (p.head<2>() - target.head<2>()).norm() < config_.target_match;
    if (!target_there)
      objects.push_back({"a jar placed before", p.head<2>(), config_.jar_radius, p.z() + config_.jar_height});
  }
  ArmScene scene(places_, info, cells, objects, config_.scene);
  if (config_.use_height_map && height_map) {
    // The jar being grasped, the place spot and the carried jar are no obstacles.
    std::vector<Eigen::Vector2d> clear;
    if (action == Action::GRASP || action == Action::PLACE) clear.push_back(target.head<2>());
    if (holding) clear.push_back(grasp_point.head<2>());
    const auto seen = dds::from_msg(*height_map);
    scene.add_seen_heights(seen.info, seen.data, clear);
  }
  return scene;
}

std::optional<std::string> ManipulationNode::label_error_locked(Nanos t, const std::string& label,
                                                                const Eigen::Vector3d& target) const {
  const auto detections = detections_->settled(t);
  std::vector<std::string> seen;
  std::optional<Eigen::Vector2d> nearest;  // of the tracks with that label (a jar that moved has several)
  if (detections)
    for (const auto& d : detections->detections()) {
      const Eigen::Vector2d at(d.position().x(), d.position().y());
      if (d.label() != label) seen.push_back(d.label());
      else if (!nearest || (at - target.head<2>()).norm() < (*nearest - target.head<2>()).norm()) nearest = at;
    }
  if (nearest) {
    const double off = (*nearest - target.head<2>()).norm();
    if (off < config_.target_match) return std::nullopt;
    return fmt::format("object_label '{}' was seen at ({:.2f}, {:.2f}), {:.2f} m from the target ({:.2f}, {:.2f}): "
                       "more than target_match, {} m",
                       label, nearest->x(), nearest->y(), off, target.x(), target.y(), config_.target_match);
  }
  return fmt::format("object_label '{}': no detection has that label (seen: {})", label,
                     seen.empty() ? std::string("none") : fmt::format("{}", fmt::join(seen, ", ")));
}

void ManipulationNode::start_locked(const tiago_msgs::msg::ManipulateGoal& g, Nanos t) {
  if (active_) {
    if (active_->task) {
      const auto state = state_locked();
      way_out_ = {active_->task->way_out(), state ? state->q : Eigen::VectorXd()};
    }
    finish_locked(Code::CANCELLED, "preempted by " + dds::to_string(g.goal_id()));
  }
  active_ = std::make_unique<Active>();
  active_->goal = g;
  active_->id = dds::to_string(g.goal_id());
  const auto state = state_locked();
  const auto pose = pose_source_->latest();
  if (!state || !pose) return finish_locked(Code::INTERNAL, "no joint states, gripper state or pose yet");
  // The target in base_link, from the robot's own pose.
  const BasePose base_pose = pose->pose;
  const auto base = kinematics_.base_link_in_world(base_pose.x, base_pose.y, base_pose.yaw);
  const Eigen::Vector3d world(g.target().x(), g.target().y(), g.target().z());
  if (!world.allFinite()) return finish_locked(Code::INVALID_GOAL, "the target is not finite");
  // A grasp may name its jar: that detection, which must be at the target,
  // is then the jar taken, not whichever is nearest the target.
  if (!g.object_label().empty()) {
    if (g.action() != Action::GRASP)
      return finish_locked(Code::INVALID_GOAL, fmt::format("object_label '{}' names the jar of a grasp (action {}), "
                                                           "and action {} takes none",
                                                           g.object_label(), Action::GRASP, g.action()));
    if (const auto why = label_error_locked(t, g.object_label(), world)) return finish_locked(Code::INVALID_GOAL, *why);
  }
  const auto& robot = kinematics_.description();
  const double finger_limit =
      robot.gripper.finger_joints.empty() ? 0.0 : robot.joint(robot.gripper.finger_joints.front()).effort;
  if (!(g.max_force() >= 0 && g.max_force() <= finger_limit))
    return finish_locked(Code::INVALID_GOAL,
                         fmt::format("max_force {} N: expected 0 (the configured one) up to the fingers' limit, {} N",
                                     g.max_force(), finger_limit));
  const Eigen::Vector3d target = base.inverse() * world;
  TaskConfig c = config_.task;
  if (g.max_force() > 0) c.grasp_force = g.max_force();
  // The way out of where the last request stopped comes first, and the
  // plan starts where it ends.
  constexpr double kStillThere = 0.05;  // rad (m for the torso): no joint moved more since
  const auto arm_moved = [&](const Eigen::VectorXd& from) {
    return from.size() != state->q.size() || (from - state->q).cwiseAbs().maxCoeff() > kStillThere;
  };
  if (!way_out_.steps.empty() && arm_moved(way_out_.from)) way_out_ = {};
  Eigen::VectorXd start = state->q;
  bool opens = false;
  for (const auto& s : way_out_.steps) {
    if (s.kind == Step::Kind::kMove) start = s.target;
    if (s.kind == Step::Kind::kGripper && s.gripper_position > c.closed_below) opens = true;
  }
  // What the arm's moves are checked against: the scene now, from where the
  // base stands, carrying a jar if the fingers hold one.
  const bool holding = !opens && std::min(state->left_force, state->right_force) >= c.force_threshold &&
                       !(state->left_finger < c.closed_below && state->right_finger < c.closed_below);
  const Eigen::Vector3d grasp_point = base * kinematics_.pose("hold_frame", start).translation();
  std::string target_label = g.object_label();
  const ArmScene scene = config_.check_motions ? scene_locked(t, world, g.action(), holding, grasp_point, target_label)
                                               : ArmScene();
  const ArmChecker checker(arm_model_, scene, base_pose,
                           holding ? std::optional<HeldObject>(HeldObject{config_.jar_radius, config_.jar_height, c.grasp_pitch})
                                   : std::nullopt);
  MotionChecks checks{checker, config_.planner, config_.ik_candidates};
  if (g.action() == Action::GRASP) {
    const Eigen::Vector3d jar = base * target;
    checks.target = SceneObject{target_label.empty() ? "the jar to grasp" : target_label, jar.head<2>(),
                                config_.jar_radius, jar.z() + config_.jar_height / 2};
    checks.grasped = HeldObject{config_.jar_radius, config_.jar_height, c.grasp_pitch};
  }
  const MotionChecks* guard = config_.check_motions ? &checks : nullptr;
  Plan plan;
  switch (g.action()) {
    case Action::NAMED_POSE: plan = plan_named_pose(kinematics_, g.pose_name(), start, c, guard); break;
    case Action::REACH: plan = plan_reach(ik_, target, start, c); break;
    case Action::GRASP: plan = plan_grasp(ik_, target, start, c, guard); break;
    case Action::PLACE: plan = plan_place(ik_, target, config_.jar_height / 2, start, c, guard); break;
    case Action::RELEASE: plan = plan_release(c); break;
    default: return finish_locked(Code::INVALID_GOAL, fmt::format("unknown action {}", g.action()));
  }
  if (plan.error != TaskError::kOk) return finish_locked(code_of(plan.error), plan.message);
  if (!way_out_.steps.empty()) {
    log::info("manipulation: {} first backs the arm out the way the last request took it in ({} step(s))", active_->id,
              way_out_.steps.size());
    plan.steps.insert(plan.steps.begin(), way_out_.steps.begin(), way_out_.steps.end());
    way_out_ = {};
  }
  active_->task.emplace(std::move(plan.steps), kinematics_, c);
  active_->target_label = target_label;
  log::info("manipulation: {} accepted (action {}{}), cost {:.2f}, planned in {:.1f} ms", active_->id, g.action(),
            g.pose_name().empty() ? "" : ", pose " + g.pose_name(), plan.cost, 1e3 * plan.planning_seconds);
  if (guard)
    log::info("manipulation: {} {}", active_->id, plan.replanned.empty() ? std::string("straight moves, none touches the known scene")
                                                          : fmt::format("{}", fmt::join(plan.replanned, "; ")));
}

void ManipulationNode::on_tick(Nanos t) {
  if (!ready_) return;
  std::lock_guard lock(mutex_);
  server_->cancels_due(t, [&](const tiago_msgs::msg::GoalId& id) {
    if (active_ && active_->id == dds::to_string(id) && !active_->leaving) {
      // Beside a jar, the arm backs out the way it came before the goal
      // ends (a tuck from there swept a finger into the jar).
      if (auto out = active_->task ? active_->task->way_out() : std::vector<Step>{}; !out.empty()) {
        log::info("manipulation: {} cancelled in '{}': the arm backs out the way it came ({} step(s))", active_->id,
                  active_->task->phase(), out.size());
        active_->task.emplace(std::move(out), kinematics_, config_.task);
        active_->leaving = true;
        active_->last_phase.clear();
        return;
      }
      // Else stop where the arm is: its targets become its positions. Not
      // the fingers': a finger told to stay where it stalls on a jar lets
      // go of it (a grasp cancelled in its lift dropped the jar).
      if (const auto s = state_locked()) {
        tiago_msgs::msg::JointCommand stop;
        stop.header(dds::header(t, "base_link"));
        const auto& fingers = kinematics_.description().gripper.finger_joints;
        for (std::size_t i = 0; i < kinematics_.joint_names().size(); ++i) {
          if (std::find(fingers.begin(), fingers.end(), kinematics_.joint_names()[i]) != fingers.end()) continue;
          stop.name().push_back(kinematics_.joint_names()[i]);
          stop.position().push_back(s->q[static_cast<Eigen::Index>(i)]);
        }
        joints_pub_->publish(stop);
      }
      finish_locked(Code::CANCELLED, "cancelled");
    }
  });
  server_->goals_due(t, [&](const tiago_msgs::msg::ManipulateGoal& g) {
    start_locked(g, t);
    return true;
  });
  if (!active_ || !active_->task) return;
  const auto state = state_locked();
  if (!state) return;
  auto& task = *active_->task;
  const auto cmd = task.update(*state, to_seconds(t));
  if (cmd.joints) {
    tiago_msgs::msg::JointCommand j;
    j.header(dds::header(t, "base_link"));
    for (std::size_t i = 0; i < kinematics_.joint_names().size(); ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      if ((*cmd.velocities)[k] <= 0) continue;  // not moved by this step (the fingers)
      j.name().push_back(kinematics_.joint_names()[i]);
      j.position().push_back((*cmd.joints)[k]);
      j.max_velocity().push_back((*cmd.velocities)[k]);
    }
    joints_pub_->publish(j);
  }
  if (cmd.gripper_position) {
    tiago_msgs::msg::GripperCommand gc;
    gc.header(dds::header(t, "gripper_link"));
    gc.position(*cmd.gripper_position);
    gc.max_force(cmd.gripper_force);
    gripper_pub_->publish(gc);
  }
  if (task.phase() != active_->last_phase && !task.done()) {
    active_->last_phase = task.phase();
    tiago_msgs::msg::ManipulateFeedback f;
    f.goal_id(active_->goal.goal_id());
    f.phase(task.phase());
    f.progress(task.progress());
    server_->publish_feedback(f);
    log::debug("manipulation: {} t = {:.2f} s: {}", active_->id, to_seconds(t), task.phase());
  }
  if (!task.done()) return;
  if (active_->leaving)
    return finish_locked(Code::CANCELLED, task.error() == TaskError::kOk
                                              ? "cancelled; the arm backed out the way it came"
                                              : "cancelled; backing out: " + task.message());
  if (task.error() != TaskError::kOk) way_out_ = {task.way_out(), state->q};
  finish_locked(code_of(task.error()), task.error() == TaskError::kOk ? "done" : task.message());
}

}  // namespace tiago::manipulation
