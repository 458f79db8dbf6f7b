#include "services/navigation/navigation_node.hpp"

#include "common/dds/conversions.hpp"
#include "common/logging.hpp"
#include "common/places/places.hpp"
#include "common/robot/kinematics.hpp"
#include "common/robot/robot_description.hpp"
#include "services/mapping/scan_msg.hpp"
#include "services/navigation/obstacle_guard.hpp"

namespace tiago::navigation {

namespace Code = tiago_msgs::msg::ErrorCode_Constants;
namespace Mode = tiago_msgs::msg::NavigateGoal_Constants;

namespace {

Request to_request(const tiago_msgs::msg::NavigateGoal& g) {
  Request r;
  r.id = dds::to_string(g.goal_id());
  r.raw_mode = g.mode();
  switch (g.mode()) {
    case Mode::FOLLOW_PATH: r.mode = Request::Mode::kFollowPath; break;
    case Mode::DRIVE_STRAIGHT: r.mode = Request::Mode::kDriveStraight; break;
    case Mode::TURN_TO: r.mode = Request::Mode::kTurnTo; break;
    case Mode::STOP: r.mode = Request::Mode::kStop; break;
    default: r.mode = Request::Mode::kUnknown;
  }
  r.path = dds::from_path(g.path());
  r.goal = {g.goal().x(), g.goal().y(), g.goal().theta()};
  r.use_final_heading = g.use_final_heading();
  r.through_unknown = g.through_unknown();
  r.position_tolerance = g.position_tolerance();
  r.heading_tolerance = g.heading_tolerance();
  r.distance = g.distance();
  r.max_speed = g.max_speed();
  return r;
}

std::uint16_t error_code(const Result& r) {
  switch (r.status) {
    case Result::Status::kOk: return Code::OK;
    case Result::Status::kTimeout: return Code::TIMEOUT;
    case Result::Status::kCancelled: return Code::CANCELLED;
    case Result::Status::kInvalidGoal: return Code::INVALID_GOAL;
    case Result::Status::kBlocked: return Code::NAV_BLOCKED;
    case Result::Status::kNoPose: return Code::NAV_NO_POSE;
    case Result::Status::kPlanFailed: return static_cast<std::uint16_t>(r.plan_code);
  }
  return Code::INTERNAL;
}

}  // namespace

NavigationNode::NavigationNode(dds::Node& node, const NavigationConfig& config) : config_(config) {
  const auto robot = robot::load_robot(config.robot.empty() ? robot::default_robot_file()
                                                            : std::filesystem::path(config.robot));
  const robot::Kinematics k(robot);
  sweeps_ = SweepMemory(k.pose(robot.lidar.frame, k.neutral()).translation().head<2>());
  Port& port = *this;
  navigator_ = std::make_unique<Navigator>(
      config, RobotLimits{robot.base.wheel_radius, robot.base.wheel_separation, robot.base.footprint_radius,
                          robot.base.max_wheel_acceleration},
      port);

  lockstep_ = std::make_unique<dds::LockstepParticipant>(
      node, node.name(), [this](Nanos t) { on_tick(t); }, config.lockstep, [this] {
        return ready_ && wheels_pub_->matched() > 0 && pose_source_->matched() &&
               scan_sub_->matched() > 0 && planner_->servers() > 0;
      });
  wheels_pub_ = node.publisher<tiago_msgs::msg::WheelSpeeds>("cmd/wheels", dds::Qos::reliable());
  for (const auto& surface : places::load_places(config.places.empty() ? places::default_places_file()
                                                                       : std::filesystem::path(config.places))
                                 .surfaces)
    solids_.push_back({surface.lo(), surface.hi()});
  // Published every 0.5 s: kSettled and one period, and one to spare.
  seen_ = std::make_unique<dds::History<nav_msgs::msg::OccupancyGrid>>(node, "height_map", dds::Qos::latched(), 4);
  pose_source_ = std::make_unique<dds::PoseSource>(node, robot);
  scan_sub_ = node.subscribe<sensor_msgs::msg::LaserScan>("scan", dds::Qos::sensor(), [this](const auto& m) {
    std::lock_guard lock(mutex_);
    scan_ = m;
  });
  planner_ = std::make_unique<dds::PlanClient>(node, "plan", *lockstep_);
  server_ = std::make_unique<dds::NavigateLockstepServer>(node, "navigate", *lockstep_);
  ready_ = true;
}

NavigationNode::~NavigationNode() {
  ready_ = false;
  lockstep_->stop();  // no more ticks
  {
    std::lock_guard lock(mutex_);
    navigator_->stop(lockstep_->now(), measured_, "navigation is stopping");
  }
  // The server and the client hold pointers to the participant: they go first.
  server_.reset();
  planner_.reset();
  lockstep_.reset();
}

std::uint64_t NavigationNode::goals_served() const {
  std::lock_guard lock(mutex_);
  return navigator_->served();
}

void NavigationNode::wheels(const WheelSpeeds& w) {
  tiago_msgs::msg::WheelSpeeds m;
  m.header(dds::header(lockstep_->now(), "base_link"));
  m.left(w.left);
  m.right(w.right);
  wheels_pub_->publish(m);
}

void NavigationNode::result(const Result& r) {
  tiago_msgs::msg::NavigateResult m;
  if (const auto it = started_.find(r.id); it != started_.end()) {
    m.goal_id(it->second);
    started_.erase(it);
  }
  m.error_code(error_code(r));
  m.message(r.message);
  m.final_pose().x(r.final_pose.x);
  m.final_pose().y(r.final_pose.y);
  m.final_pose().theta(r.final_pose.yaw);
  m.distance_driven(r.distance_driven);
  server_->send_result(m);
}

void NavigationNode::feedback(const Feedback& f) {
  tiago_msgs::msg::NavigateFeedback m;
  if (const auto it = started_.find(f.id); it != started_.end()) m.goal_id(it->second);
  m.distance_remaining(f.distance_remaining);
  m.pose().x(f.pose.x);
  m.pose().y(f.pose.y);
  m.pose().theta(f.pose.yaw);
  server_->publish_feedback(m);
}

std::uint64_t NavigationNode::plan(const PlanRequest& r) {
  tiago_msgs::msg::PlanGoal pg;
  pg.start().x(r.start.x());
  pg.start().y(r.start.y());
  pg.goal().x(r.goal.x());
  pg.goal().y(r.goal.y());
  pg.through_unknown(r.through_unknown);
  return planner_->send(pg, from_seconds(config_.plan_timeout), lockstep_.get(), dds::Hold::kUntilResult);
}

std::optional<PlanReply> NavigationNode::plan_reply(std::uint64_t seq, Nanos t) {
  const auto r = planner_->result(seq);
  if (!r || !dds::sent_before(r->goal_id(), t)) return std::nullopt;
  planner_->forget(seq);
  return PlanReply{r->error_code() == Code::OK, r->error_code(), r->message(), dds::from_path(r->path())};
}

void NavigationNode::on_tick(Nanos t) {
  if (!ready_) return;
  std::lock_guard lock(mutex_);
  server_->cancels_due(t, [&](const dds::GoalId& id) { navigator_->cancel(dds::to_string(id), t, measured_); });
  if (const auto e = pose_source_->latest()) {
    if (pose_stamp_ >= Nanos{0} && e->stamp > pose_stamp_)
      sweeps_.moved(e->linear, e->angular, to_seconds(e->stamp - pose_stamp_));
    measured_.pose = Pose2{e->pose.x, e->pose.y, e->pose.yaw};
    measured_.odometry = {e->linear, e->angular};
    pose_stamp_ = e->stamp;
  }
  server_->goals_due(t, [&](const tiago_msgs::msg::NavigateGoal& g) {
    const Request r = to_request(g);
    started_[r.id] = g.goal_id();
    if (navigator_->offer(r, t, measured_)) return true;
    started_.erase(r.id);
    return false;
  });
  // The sweep of this tick with the pose of this tick: the simulator sends
  // the scan before the pose, and both before the clock.
  if (scan_ && measured_.pose) {
    const Nanos ts = dds::from_msg(scan_->header().stamp());
    if (ts == pose_stamp_) obstacles_ = sweeps_.update(mapping::to_scan(*scan_), *measured_.pose);
    if (ts <= pose_stamp_) scan_.reset();
  }
  // What the camera saw, as every lockstep run had it.
  if (const auto seen = seen_->settled(t); seen && dds::from_msg(seen->header().stamp()) != seen_stamp_) {
    seen_stamp_ = dds::from_msg(seen->header().stamp());
    const auto g = dds::from_msg(*seen);
    const auto cells = mapping::seen_obstacle_cells(g.info, g.data, solids_, config_.seen_layer);
    seen_points_.clear();
    for (std::size_t i = 0; i < cells.size(); ++i)
      if (cells[i]) seen_points_.push_back(g.info.centre(g.info.cell(static_cast<int>(i))));
  }
  const std::vector<Eigen::Vector2d>* in_the_way = obstacles_ ? &*obstacles_ : nullptr;
  std::vector<Eigen::Vector2d> all;
  if (obstacles_ && measured_.pose && !seen_points_.empty()) {
    all = *obstacles_;
    const Eigen::Vector2d at(measured_.pose->x, measured_.pose->y);
    for (const auto& p : seen_points_)
      if ((p - at).norm() < config_.seen_range) all.push_back(p);
    in_the_way = &all;
  }
  const auto unseen = measured_.pose ? sweeps_.remembered(*measured_.pose) : std::vector<Eigen::Vector2d>{};
  navigator_->tick(t, measured_, in_the_way, &unseen);
}

}  // namespace tiago::navigation
