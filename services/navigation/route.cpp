#include "services/navigation/route.hpp"

#include "common/config.hpp"
#include "common/logging.hpp"
#include "common/shutdown.hpp"

#include <cmath>

namespace tiago::navigation {

namespace Code = tiago_msgs::msg::ErrorCode_Constants;
namespace Mode = tiago_msgs::msg::NavigateGoal_Constants;

template <class V> void RouteFile::visit(V& v) {
  v("start_after", start_after, config::AtLeast{0});
  v("retries", retries, config::Range{0, 100});
  v("retry_after", retry_after, config::AtLeast{0});
  v("step_timeout", step_timeout, config::GreaterThan{0});
  v("steps", steps);
}

RouteFile load_route(const std::string& path) {
  auto r = config::load<RouteFile>(path);
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const auto& s = r.steps[i];
    const bool goal = s.to.size() == 2 || s.to.size() == 3;
    if (goal == std::isfinite(s.turn) || (s.to.size() != 0 && !goal))
      throw config::ConfigError(path, fmt::format("steps[{}]", i),
                                "expected either to: [x, y] or [x, y, yaw], or turn: heading");
  }
  return r;
}

namespace {
Nanos nanos(double s) { return std::chrono::duration_cast<Nanos>(std::chrono::duration<double>(s)); }
}  // namespace

RouteRunner::RouteRunner(dds::Node& node, RouteFile route, bool lockstep) : route_(std::move(route)) {
  next_try_ = nanos(route_.start_after);
  lockstep_ = std::make_unique<dds::LockstepParticipant>(node, node.name(), [this](Nanos t) { on_tick(t); }, lockstep,
                                                         [this] { return ready_ && client_->servers() > 0; });
  client_ = std::make_unique<dds::NavigateClient>(node, "navigate", *lockstep_);
  ready_ = true;
}

RouteRunner::~RouteRunner() {
  ready_ = false;
  lockstep_->stop();
  client_.reset();  // it holds a pointer to the participant
  lockstep_.reset();
}

bool RouteRunner::wait() {
  std::unique_lock lock(mutex_);
  while (!done_ && !shutdown::requested()) cv_.wait_for(lock, std::chrono::milliseconds(100));
  if (!done_) failure_ = "stopped by a signal";
  return done_ && failure_.empty();
}

std::string RouteRunner::failure() const {
  std::lock_guard lock(mutex_);
  return failure_;
}

void RouteRunner::finish_locked() {
  // Time stops here until this participant leaves: a simulator run with
  // stop_on_leave then ends on this very tick, every time.
  lockstep_->hold();
  done_ = true;
  cv_.notify_all();
}

void RouteRunner::on_tick(Nanos t) {
  if (!ready_) return;
  std::lock_guard lock(mutex_);
  if (done_) return;
  if (seq_) {
    const auto r = client_->result(*seq_);
    if (!r || !dds::sent_before(r->goal_id(), t)) return;
    client_->forget(*seq_);
    seq_.reset();
    if (r->error_code() == Code::OK) {
      log::info("route: step {} of {} done at ({:.2f}, {:.2f}), t = {:.1f} s", step_ + 1, route_.steps.size(),
                r->final_pose().x(), r->final_pose().y(), std::chrono::duration<double>(t).count());
      ++step_;
      attempt_ = 0;
    } else if (attempt_ < route_.retries) {
      ++attempt_;
      log::warn("route: step {} failed ({}), trying again", step_ + 1, r->message());
      next_try_ = t + nanos(route_.retry_after);
      return;
    } else {
      failure_ = fmt::format("step {} failed: {}", step_ + 1, r->message());
      finish_locked();
      return;
    }
  }
  if (step_ >= route_.steps.size()) {
    finish_locked();
    return;
  }
  if (t < next_try_) return;
  const auto& s = route_.steps[step_];
  tiago_msgs::msg::NavigateGoal g;
  if (std::isfinite(s.turn)) {
    g.mode(Mode::TURN_TO);
    g.goal().theta(s.turn);
  } else {
    g.mode(Mode::FOLLOW_PATH);
    g.goal().x(s.to[0]);
    g.goal().y(s.to[1]);
    g.use_final_heading(s.to.size() == 3);
    if (s.to.size() == 3) g.goal().theta(s.to[2]);
  }
  seq_ = client_->send(g, nanos(route_.step_timeout), lockstep_.get(), dds::Hold::kUntilAccepted);
}

}  // namespace tiago::navigation
