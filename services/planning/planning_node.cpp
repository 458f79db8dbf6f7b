#include "services/planning/planning_node.hpp"

#include "common/config.hpp"
#include "common/dds/conversions.hpp"
#include "common/logging.hpp"
#include "services/planning/ompl_planner.hpp"

#include <cmath>

namespace tiago::planning {

using tiago_msgs::msg::ErrorCode_Constants::CANCELLED;
using tiago_msgs::msg::ErrorCode_Constants::INVALID_GOAL;
using tiago_msgs::msg::ErrorCode_Constants::OK;
using tiago_msgs::msg::ErrorCode_Constants::PLAN_GOAL_OCCUPIED;
using tiago_msgs::msg::ErrorCode_Constants::PLAN_GOAL_UNKNOWN;
using tiago_msgs::msg::ErrorCode_Constants::PLAN_NO_MAP;
using tiago_msgs::msg::ErrorCode_Constants::PLAN_NO_PATH;
using tiago_msgs::msg::ErrorCode_Constants::PLAN_START_OCCUPIED;
using tiago_msgs::msg::ErrorCode_Constants::TIMEOUT;

template <class V> void PlanningConfig::visit(V& v) {
  v("cost_weight", cost_weight, config::AtLeast{0});
  v("unknown_blocks", unknown_blocks);
  v("start_search_radius", start_search_radius, config::Range{0, 5});
  v("goal_tolerance", goal_tolerance, config::Range{0, 5});
  v("default_time_limit", default_time_limit, config::GreaterThan{0});
  v("max_time_limit", max_time_limit, config::GreaterThan{0});
  v("seed", seed);
  v("lockstep", lockstep);
}

PlannerConfig PlanningConfig::planner() const {
  PlannerConfig p;
  p.astar.cost_weight = cost_weight;
  p.astar.traversability.unknown_blocks = unknown_blocks;
  p.start_search_radius = start_search_radius;
  p.goal_tolerance = goal_tolerance;
  p.default_time_limit = default_time_limit;
  return p;
}

PlanningConfig load_planning_config(const std::string& path) { return config::load<PlanningConfig>(path); }

namespace {

std::uint16_t code_of(PlanError e) {
  switch (e) {
    case PlanError::kOk: return OK;
    case PlanError::kNoMap: return PLAN_NO_MAP;
    case PlanError::kStartOccupied: return PLAN_START_OCCUPIED;
    case PlanError::kGoalOccupied: return PLAN_GOAL_OCCUPIED;
    case PlanError::kGoalUnknown: return PLAN_GOAL_UNKNOWN;
    case PlanError::kNoPath: return PLAN_NO_PATH;
    case PlanError::kTimeout: return TIMEOUT;
    case PlanError::kInvalid: return INVALID_GOAL;
  }
  return INVALID_GOAL;
}

}  // namespace

PlanningNode::PlanningNode(dds::Node& node, const PlanningConfig& config)
    : config_(config), planner_(config.planner()) {
  init_ompl(config.seed);
  path_pub_ = node.publisher<nav_msgs::msg::Path>("path", dds::Qos::latched());
  cspace_sub_ = node.subscribe<nav_msgs::msg::OccupancyGrid>(
      "cspace", dds::Qos::latched(), [this](const nav_msgs::msg::OccupancyGrid& m) {
        try {
          auto g = dds::from_msg(m);
          std::lock_guard lock(mutex_);
          cspaces_.emplace_back(dds::from_msg(m.header().stamp()), std::move(g));
          if (cspaces_.size() > 2) cspaces_.pop_front();
        } catch (const std::invalid_argument& e) {
          log::warn("planning: ignored a configuration space: {}", e.what());
        }
      });
  // Plans need a map: join once the mapping service is there (or alone,
  // after the participant's wait, when it is not).
  lockstep_ = std::make_unique<dds::LockstepParticipant>(node, node.name(), nullptr, config.lockstep,
                                                         [this] { return cspace_sub_->matched() > 0; });
  server_ = std::make_unique<dds::PlanServer>(
      node, "plan", [this](dds::PlanServer&, const tiago_msgs::msg::PlanGoal& g) { on_goal(g); },
      [this](dds::PlanServer&, const tiago_msgs::msg::GoalId& id) {
        std::lock_guard lock(mutex_);
        cancelled_.insert(dds::to_string(id));
      });
  // Only now: a goal can arrive while the server is being made, and the
  // worker answers through server_. Such a goal waits in the queue.
  worker_ = std::thread([this] { work(); });
}

PlanningNode::~PlanningNode() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  worker_.join();  // a plan under way still answers through server_
  server_.reset();
}

std::uint64_t PlanningNode::plans_served() const {
  std::lock_guard lock(mutex_);
  return served_;
}

void PlanningNode::on_goal(const tiago_msgs::msg::PlanGoal& g) {
  // Held before the next tick can be acknowledged: the plan happens
  // between this tick and the next, whatever the machine's speed.
  lockstep_->hold();
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(g);
  }
  cv_.notify_all();
}

void PlanningNode::work() {
  while (true) {
    tiago_msgs::msg::PlanGoal goal;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_ || queue_.empty()) return;
      goal = queue_.front();
      queue_.pop_front();
    }
    const auto result = answer(goal);
    if (result.error_code() == OK) path_pub_->publish(result.path());
    server_->send_result(result);
    {
      std::lock_guard lock(mutex_);
      ++served_;
    }
    lockstep_->release();
  }
}

tiago_msgs::msg::PlanResult PlanningNode::answer(const tiago_msgs::msg::PlanGoal& g) {
  tiago_msgs::msg::PlanResult r;
  r.goal_id(g.goal_id());
  const std::string id = dds::to_string(g.goal_id());
  grid::OccupancyGrid cspace;
  {
    std::lock_guard lock(mutex_);
    if (cancelled_.erase(id)) {
      r.error_code(CANCELLED);
      r.message("cancelled before planning");
      return r;
    }
    // Each cspace is stamped with the tick that made it.
    const Nanos sent = dds::from_msg(g.goal_id().stamp());
    for (auto it = cspaces_.rbegin(); it != cspaces_.rend(); ++it) {
      cspace = it->second;
      if (it->first < sent) break;
    }
  }
  PlanRequest req;
  req.start = {g.start().x(), g.start().y()};
  req.goal = {g.goal().x(), g.goal().y()};
  req.planner = g.planner().empty() ? "astar" : g.planner();
  req.time_limit = g.time_limit();
  if (g.goal_tolerance() != 0) req.goal_tolerance = g.goal_tolerance();  // 0: the configured one; -1 is refused
  req.through_unknown = g.through_unknown();
  PlanOutcome out;
  if (!std::isfinite(req.time_limit) || req.time_limit < 0 || req.time_limit > config_.max_time_limit) {
    out.error = PlanError::kInvalid;
    out.message = fmt::format("time limit {} s is not in [0, {}]", req.time_limit, config_.max_time_limit);
  } else {
    out = planner_.plan(cspace, req);
  }
  r.error_code(code_of(out.error));
  r.planning_time(out.seconds);
  const Nanos now = lockstep_->now();
  if (out.error == PlanError::kOk) {
    r.path(dds::to_path(out.path, now));
    r.length(out.length);
    r.message(fmt::format("{}: {} waypoints, {:.2f} m in {:.1f} ms", req.planner, out.path.size(), out.length,
                          1e3 * out.seconds));
    log::info("planning: {} ({:.2f}, {:.2f}) -> ({:.2f}, {:.2f}): {}", id, req.start.x(), req.start.y(),
              req.goal.x(), req.goal.y(), r.message());
  } else {
    r.message(fmt::format("{}: {}", to_string(out.error), out.message));
    log::warn("planning: {} ({:.2f}, {:.2f}) -> ({:.2f}, {:.2f}): {}", id, req.start.x(), req.start.y(),
              req.goal.x(), req.goal.y(), r.message());
  }
  return r;
}

}  // namespace tiago::planning
