#pragma once
/// @file
/// The goal/feedback/result/cancel request pattern over DDS, used by plan,
/// navigate and manipulate. For an action "navigate" the topics are
/// rt/navigate/goal, rt/navigate/status, rt/navigate/feedback,
/// rt/navigate/result and rt/navigate/cancel.
///
/// Two DDS races are handled here. A reliable volatile reader that matches
/// a writer a moment after the writer matched it misses what was written
/// in between, so a client repeats a goal (every kResendPeriod of wall
/// time) until the server's status, feedback or result shows it arrived;
/// the server ignores copies but acknowledges each. Results are latched
/// (transient local), so one sent before the client's reader matched still
/// arrives.
///
/// Every Goal, Feedback and Result type has a `goal_id` (tiago_msgs GoalId);
/// every Result has `error_code` and `message`. A client's timeouts run on
/// the Clock it is given (simulation time in the stack): a goal that no
/// server takes, or that gets no result in time, ends with a TIMEOUT result
/// whose message says which.
///
/// A server that leaves (its process died, or it stopped) takes the goals
/// it was serving with it: the client ends them at once with SERVER_LOST,
/// so that its caller can retry them, on a restarted server for instance,
/// instead of waiting out their timeout. Any reader of the goal topic that
/// leaves counts: there is one server per action.

#include "common/clock.hpp"
#include "common/dds/lockstep.hpp"
#include "common/dds/sim_clock.hpp"
#include "common/dds/types.hpp"
#include "common/request_tracker.hpp"
#include "common/shutdown.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <map>
#include <mutex>
#include <string>

namespace tiago::dds {

using tiago_msgs::msg::GoalCancel;
using tiago_msgs::msg::GoalId;
using tiago_msgs::msg::GoalStatus;
namespace ErrorCode = tiago_msgs::msg::ErrorCode_Constants;

inline std::string to_string(const GoalId& id) { return fmt::format("{}#{}", id.client(), id.seq()); }
inline bool operator==(const GoalId& a, const GoalId& b) { return a.seq() == b.seq() && a.client() == b.client(); }

/// A name for a client that differs between processes and runs, so that a
/// latched result of an earlier run is never taken for one of ours.
std::string unique_client_name(const std::string& node_name);

/// True if a message stamped by its sender (GoalId::stamp) was sent before
/// the tick `now`: in lockstep, what a peer sent during tick t is acted on
/// at tick t + 1, never at t, however early it arrived.
inline bool sent_before(const GoalId& id, Nanos now) { return from_msg(id.stamp()) < now; }

/// How long a goal holds the sender's lockstep participant, so that the
/// exchange happens between two ticks whatever the machine's speed.
enum class Hold {
  kNone,
  kUntilAccepted,  ///< until the server has the goal (it starts it on its next tick)
  kUntilResult,    ///< until the result is here (a request that takes no simulation time)
};

/// A hold a goal keeps on its sender's lockstep participant.
struct Held {
  LockstepParticipant* participant{nullptr};
  std::uint64_t token{0};
  void release() const {
    if (participant) participant->release(token);
  }
};

template <class GoalT, class FeedbackT, class ResultT> class ActionClient {
 public:
  ActionClient(Node& node, const std::string& action, const Clock& clock)
      : action_(action),
        client_(unique_client_name(node.name())),
        clock_(clock),
        goal_pub_(node.publisher<GoalT>(action + "/goal", Qos::reliable())),
        cancel_pub_(node.publisher<GoalCancel>(action + "/cancel", Qos::reliable())),
        receipt_pub_(node.publisher<GoalCancel>(action + "/result_receipt", Qos::reliable(20))),
        status_sub_(node.subscribe<GoalStatus>(action + "/status", Qos::reliable(),
                                               [this](const GoalStatus& s) { on_status(s); })),
        feedback_sub_(node.subscribe<FeedbackT>(action + "/feedback", Qos::sensor(10),
                                                [this](const FeedbackT& f) { on_feedback(f); })),
        result_sub_(node.subscribe<ResultT>(action + "/result", Qos::latched(kResultHistory),
                                            [this](const ResultT& r) { on_result(r); })) {}

  /// Starts a goal (its goal_id is filled in) that must finish within
  /// `timeout` on the client's clock. Never blocks: a goal is held back
  /// until a server has matched, and sent then.
  ///
  /// With a lockstep participant and a Hold, the participant acknowledges
  /// no tick until the server has accepted the goal or answered it.
  std::uint64_t send(GoalT goal, Nanos timeout, LockstepParticipant* lockstep = nullptr, Hold hold = Hold::kNone) {
    std::uint64_t seq = 0;
    // Held before the goal leaves: the answer may come at once. A server
    // that never answers costs 2 s of wall time, then time moves on (and
    // the goal is sent again).
    Held held;
    if (lockstep && hold != Hold::kNone)
      held = {lockstep, lockstep->hold_for(std::chrono::seconds(2), "'" + action_ + "' to answer")};
    {
      std::lock_guard lock(mutex_);
      seq = tracker_.start(clock_.now(), timeout);
      goal.goal_id().client(client_);
      goal.goal_id().seq(seq);
      goal.goal_id().stamp(to_msg(clock_.now()));
      pending_[seq] = Pending{std::move(goal), timeout, std::nullopt, std::nullopt, {}, held, hold, {}};
    }
    update();
    return seq;
  }

  /// The goal's state now (sends held-back goals and applies timeouts first).
  GoalState state(std::uint64_t seq) {
    update();
    std::lock_guard lock(mutex_);
    return tracker_.state(seq);
  }

  std::optional<FeedbackT> feedback(std::uint64_t seq) {
    std::lock_guard lock(mutex_);
    auto it = pending_.find(seq);
    return it == pending_.end() ? std::nullopt : it->second.feedback;
  }

  /// The result once the goal is final: the server's, or a TIMEOUT result
  /// made by the client. A client in lockstep should act on a server's
  /// result only at a tick after its goal_id().stamp (see sent_before).
  std::optional<ResultT> result(std::uint64_t seq) {
    update();
    std::lock_guard lock(mutex_);
    auto it = pending_.find(seq);
    return it == pending_.end() ? std::nullopt : it->second.result;
  }

  /// Asks the server to cancel; the goal ends with the server's CANCELLED
  /// result (or a timeout). A goal not yet sent ends at once. With a
  /// lockstep participant, it acknowledges no tick until the server has the
  /// cancel (so the server acts on it on its very next tick).
  void cancel(std::uint64_t seq, LockstepParticipant* lockstep = nullptr) {
    GoalCancel c;
    Held held;
    bool to_server = false;
    {
      std::lock_guard lock(mutex_);
      auto state = tracker_.state(seq);
      if (is_final(state)) return;
      auto& p = pending_.at(seq);
      if (state == GoalState::kWaitingForServer) {
        tracker_.on_result(seq);
        p.result = make_result(seq, ErrorCode::CANCELLED, "cancelled before any server took it");
        held = std::exchange(p.held, Held{});
      } else {
        c.goal_id() = p.goal.goal_id();
        c.goal_id().stamp(to_msg(clock_.now()));
        tracker_.mark_cancelling(seq);
        to_server = true;
        // Held before the cancel leaves: the receipt may come at once.
        if (lockstep && !p.cancel_held.participant)
          p.cancel_held = {lockstep, lockstep->hold_for(std::chrono::seconds(2), "'" + action_ + "' to get a cancel")};
      }
    }
    held.release();
    if (to_server) cancel_pub_->publish(c);
  }

  /// Asks the server to cancel whatever goal it serves, whoever sent it: a
  /// GoalCancel without a client (as ROS 2's cancel with a zero goal id).
  /// For a client that takes over from one that died mid-request, before it
  /// decides anything. Waits up to `wall_limit` for a server and its
  /// receipt, sending again every kResendPeriod; false if none came. The
  /// server acts on it at its first tick after now.
  bool cancel_all(std::chrono::milliseconds wall_limit) {
    GoalCancel c;
    c.goal_id().stamp(to_msg(clock_.now()));
    {
      std::lock_guard lock(mutex_);
      cancel_all_received_ = false;
    }
    const auto end = std::chrono::steady_clock::now() + wall_limit;
    while (std::chrono::steady_clock::now() < end && !shutdown::requested()) {
      if (cancel_pub_->matched() > 0) cancel_pub_->publish(c);
      std::unique_lock lock(mutex_);
      if (cv_.wait_for(lock, kResendPeriod, [&] { return cancel_all_received_; })) return true;
    }
    return false;
  }

  /// Drops the records of a final goal.
  void forget(std::uint64_t seq) {
    Held held, cancel_held;
    {
      std::lock_guard lock(mutex_);
      auto it = pending_.find(seq);
      if (it != pending_.end()) {
        held = std::exchange(it->second.held, Held{});
        cancel_held = std::exchange(it->second.cancel_held, Held{});
      }
      pending_.erase(seq);
      tracker_.forget(seq);
    }
    held.release();
    cancel_held.release();
  }

  /// Sends a goal and waits for its result. Waits on the client's clock,
  /// and at most `wall_limit` of wall time in case that clock stalls (a
  /// SimClock with no simulator running). Ends at once, cancelling the
  /// goal, when the program is asked to stop.
  ResultT call(GoalT goal, Nanos timeout, std::chrono::milliseconds wall_limit = std::chrono::seconds(60)) {
    const auto seq = send(std::move(goal), timeout);
    const auto wall_end = std::chrono::steady_clock::now() + wall_limit;
    while (!is_final(state(seq))) {
      if (shutdown::requested()) {
        cancel(seq);
        forget(seq);
        return make_result(seq, ErrorCode::CANCELLED, fmt::format("'{}': the program is stopping", action_));
      }
      if (std::chrono::steady_clock::now() >= wall_end) {
        cancel(seq);
        forget(seq);
        return make_result(seq, ErrorCode::TIMEOUT,
                           fmt::format("'{}': no result within {} s of wall time (is the clock running?)", action_,
                                       std::chrono::duration<double>(wall_limit).count()));
      }
      std::unique_lock lock(mutex_);
      cv_.wait_for(lock, std::chrono::milliseconds(5));
    }
    auto r = *result(seq);
    forget(seq);
    return r;
  }

  const std::string& client_name() const { return client_; }
  /// Servers matched on the goal topic right now.
  int servers() const { return goal_pub_->matched(); }

 private:
  static constexpr int kResultHistory = 20;
  static constexpr std::chrono::milliseconds kResendPeriod{100};
  struct Pending {
    GoalT goal;
    Nanos timeout;
    std::optional<FeedbackT> feedback;
    std::optional<ResultT> result;
    std::chrono::steady_clock::time_point last_sent{};
    Held held;                 ///< released when `hold` is met
    Hold hold{Hold::kNone};
    Held cancel_held;          ///< released when the server has the cancel
  };

  ResultT make_result(std::uint64_t seq, std::uint16_t code, const std::string& message) const {
    ResultT r;
    r.goal_id().client(client_);
    r.goal_id().seq(seq);
    r.error_code(code);
    r.message(message);
    return r;
  }

  /// Sends held-back goals once a server matched and applies timeouts.
  /// Publishes outside the lock: DDS delivers within one process
  /// synchronously, so a server here may answer before publish() returns.
  void update() {
    std::vector<GoalT> to_send;
    std::vector<Held> release;
    {
      std::lock_guard lock(mutex_);
      const auto wall = std::chrono::steady_clock::now();
      if (goal_pub_->matched() > 0) {
        for (auto seq : tracker_.waiting_for_server()) tracker_.mark_sent(seq);
        for (auto& [seq, p] : pending_) {
          if (tracker_.state(seq) == GoalState::kSent && wall - p.last_sent >= kResendPeriod) {
            to_send.push_back(p.goal);
            p.last_sent = wall;
          }
        }
      }
      if (const auto lost = goal_pub_->readers_lost(); lost != readers_lost_) {
        readers_lost_ = lost;
        abandon_locked(release);
      }
      expire_locked(release);
    }
    for (const auto& g : to_send) goal_pub_->publish(g);
    for (const auto& h : release) h.release();
    if (!release.empty()) cv_.notify_all();
  }

  /// Ends the goals a server had taken (a goal not yet taken is still sent
  /// again, to whichever server comes).
  void abandon_locked(std::vector<Held>& release) {
    for (auto& [seq, p] : pending_) {
      const auto state = tracker_.state(seq);
      if (state != GoalState::kActive && state != GoalState::kCancelling) continue;
      tracker_.on_result(seq);
      release.push_back(std::exchange(p.held, Held{}));
      release.push_back(std::exchange(p.cancel_held, Held{}));
      p.result = make_result(
          seq, ErrorCode::SERVER_LOST,
          fmt::format("the server of '{}' went away while serving the goal (was it stopped?)", action_));
    }
  }

  void expire_locked(std::vector<Held>& release) {
    for (auto [seq, was] : tracker_.expire(clock_.now())) {
      auto& p = pending_.at(seq);
      release.push_back(std::exchange(p.held, Held{}));
      release.push_back(std::exchange(p.cancel_held, Held{}));
      const double t = to_seconds(p.timeout);
      std::string why = was == GoalState::kWaitingForServer
                            ? fmt::format("no server for '{}' within {} s: is the service running?", action_, t)
                            : fmt::format("'{}' gave no result within {} s (the goal was {})", action_, t, to_string(was));
      p.result = make_result(seq, ErrorCode::TIMEOUT, why);
    }
  }

  bool ours(const GoalId& id) const { return id.client() == client_; }

  void on_status(const GoalStatus& s) {
    if (!s.accepted() && s.goal_id().client().empty()) {  // the receipt of a cancel_all
      std::lock_guard lock(mutex_);
      cancel_all_received_ = true;
      cv_.notify_all();
      return;
    }
    if (!ours(s.goal_id())) return;
    Held held;
    {
      std::lock_guard lock(mutex_);
      auto it = pending_.find(s.goal_id().seq());
      if (!s.accepted()) {  // the receipt of a cancel
        if (it != pending_.end()) held = std::exchange(it->second.cancel_held, Held{});
      } else {
        tracker_.on_feedback(s.goal_id().seq());
        if (it != pending_.end() && it->second.hold == Hold::kUntilAccepted) held = std::exchange(it->second.held, Held{});
      }
    }
    held.release();
  }

  void on_feedback(const FeedbackT& f) {
    if (!ours(f.goal_id())) return;
    std::lock_guard lock(mutex_);
    auto it = pending_.find(f.goal_id().seq());
    if (it == pending_.end()) return;
    tracker_.on_feedback(it->first);
    it->second.feedback = f;
  }

  void on_result(const ResultT& r) {
    if (!ours(r.goal_id())) return;
    // The server may hold its time until it knows the result is here, even
    // one this client no longer waits for.
    GoalCancel receipt;
    receipt.goal_id() = r.goal_id();
    receipt_pub_->publish(receipt);
    Held held, cancel_held;
    {
      std::lock_guard lock(mutex_);
      auto it = pending_.find(r.goal_id().seq());
      if (it == pending_.end() || !tracker_.on_result(it->first)) return;
      it->second.result = r;
      held = std::exchange(it->second.held, Held{});
      cancel_held = std::exchange(it->second.cancel_held, Held{});
    }
    held.release();
    cancel_held.release();
    cv_.notify_all();
  }

  std::string action_;
  std::string client_;
  const Clock& clock_;
  std::mutex mutex_;
  std::condition_variable cv_;
  RequestTracker tracker_;
  std::map<std::uint64_t, Pending> pending_;
  std::uint64_t readers_lost_{0};  ///< of the goal topic, when last looked at
  bool cancel_all_received_{false};
  std::unique_ptr<Publisher<GoalT>> goal_pub_;
  std::unique_ptr<Publisher<GoalCancel>> cancel_pub_;
  std::unique_ptr<Publisher<GoalCancel>> receipt_pub_;
  // Subscribers last: their callbacks use everything above.
  std::unique_ptr<Subscriber<GoalStatus>> status_sub_;
  std::unique_ptr<Subscriber<FeedbackT>> feedback_sub_;
  std::unique_ptr<Subscriber<ResultT>> result_sub_;
};

/// The serving side: calls `on_goal` for each new goal and `on_cancel` for
/// each cancel request (both on a DDS thread: queue the work), and sends
/// feedback and results. A goal id seen before is ignored. The callbacks
/// get the server itself: a goal may arrive before the constructor returns.
template <class GoalT, class FeedbackT, class ResultT> class ActionServer {
 public:
  using GoalCallback = std::function<void(ActionServer&, const GoalT&)>;
  using CancelCallback = std::function<void(ActionServer&, const GoalId&)>;

  ActionServer(Node& node, const std::string& action, GoalCallback on_goal, CancelCallback on_cancel = {})
      : on_goal_(std::move(on_goal)),
        on_cancel_(std::move(on_cancel)),
        status_pub_(node.publisher<GoalStatus>(action + "/status", Qos::reliable())),
        feedback_pub_(node.publisher<FeedbackT>(action + "/feedback", Qos::sensor(10))),
        result_pub_(node.publisher<ResultT>(action + "/result", Qos::latched(20))),
        goal_sub_(node.subscribe<GoalT>(action + "/goal", Qos::reliable(), [this](const GoalT& g) { take(g); })),
        cancel_sub_(node.subscribe<GoalCancel>(action + "/cancel", Qos::reliable(), [this](const GoalCancel& c) {
          if (on_cancel_) on_cancel_(*this, c.goal_id());
          // The cancel's receipt (accepted false): a client in lockstep
          // holds its tick until it has it.
          GoalStatus s;
          s.goal_id() = c.goal_id();
          s.accepted(false);
          s.message("cancel received");
          status_pub_->publish(s);
        })),
        receipt_sub_(node.subscribe<GoalCancel>(action + "/result_receipt", Qos::reliable(20),
                                                [this](const GoalCancel& c) { on_receipt(c.goal_id()); })) {}

  void publish_feedback(const FeedbackT& f) { feedback_pub_->publish(f); }
  /// Sends a result. A server in lockstep (see hold_results_in) then holds
  /// its time until the client confirms it has the result, so the client
  /// sees it on the very next tick, whatever the machine's speed.
  void send_result(ResultT r) {
    // Never stamped before its goal: a server that saw the goal before the
    // tick it was sent in still answers after it.
    if (lockstep_) r.goal_id().stamp(to_msg(std::max(lockstep_->now(), from_msg(r.goal_id().stamp()))));
    if (lockstep_) {
      const auto token = lockstep_->hold_for(std::chrono::seconds(2), "the receipt of " + to_string(r.goal_id()));
      std::lock_guard lock(mutex_);
      awaiting_receipt_[to_string(r.goal_id())] = token;
    }
    result_pub_->publish(r);
  }

  /// Makes send_result() hold `lockstep` until the client has the result.
  void hold_results_in(LockstepParticipant* lockstep) { lockstep_ = lockstep; }
  /// Clients matched on the goal topic right now.
  int clients() const { return goal_sub_->matched(); }

 private:
  void take(const GoalT& g) {
    bool first = false;
    {
      std::lock_guard lock(mutex_);
      first = seen_.insert(to_string(g.goal_id())).second;
    }
    // The goal is taken before the receipt goes: a client that waits for
    // the receipt may count on the server having the goal.
    if (first) on_goal_(*this, g);
    GoalStatus s;
    s.goal_id() = g.goal_id();
    s.accepted(true);
    status_pub_->publish(s);
  }

  void on_receipt(const GoalId& id) {
    std::optional<std::uint64_t> token;
    {
      std::lock_guard lock(mutex_);
      auto it = awaiting_receipt_.find(to_string(id));
      if (it == awaiting_receipt_.end()) return;
      token = it->second;
      awaiting_receipt_.erase(it);
    }
    lockstep_->release(*token);
  }

  GoalCallback on_goal_;
  CancelCallback on_cancel_;
  std::mutex mutex_;
  std::set<std::string> seen_;
  std::unique_ptr<Publisher<GoalStatus>> status_pub_;
  std::unique_ptr<Publisher<FeedbackT>> feedback_pub_;
  std::unique_ptr<Publisher<ResultT>> result_pub_;
  LockstepParticipant* lockstep_{nullptr};
  std::map<std::string, std::uint64_t> awaiting_receipt_;  ///< goal id -> hold token
  // Subscribers last: a goal may arrive, and be answered, before the
  // constructor returns, and their callbacks use everything above.
  std::unique_ptr<Subscriber<GoalT>> goal_sub_;
  std::unique_ptr<Subscriber<GoalCancel>> cancel_sub_;
  std::unique_ptr<Subscriber<GoalCancel>> receipt_sub_;
};

/// An ActionServer for a service in lockstep: it queues the goals and
/// cancels that arrive, and hands each to the service on the first tick
/// after the one it was sent in (sent_before), however early it arrived, so
/// that what a request makes the robot do repeats run after run. Results
/// hold the participant until the client has them (hold_results_in).
template <class GoalT, class FeedbackT, class ResultT> class LockstepServer {
 public:
  using Server = ActionServer<GoalT, FeedbackT, ResultT>;

  LockstepServer(Node& node, const std::string& action, LockstepParticipant& lockstep)
      : server_(
            node, action,
            [this](Server&, const GoalT& g) {
              std::lock_guard lock(mutex_);
              goals_.push_back(g);
            },
            [this](Server&, const GoalId& id) {
              std::lock_guard lock(mutex_);
              cancels_.push_back(id);
            }) {
    server_.hold_results_in(&lockstep);
  }

  /// Calls `cancel(goal_id)` for each cancel sent before the tick `now`, in
  /// the order they arrived, and forgets it. A cancel without a client
  /// (ActionClient::cancel_all) is one for each goal started and not yet
  /// answered.
  template <class F> void cancels_due(Nanos now, F&& cancel) {
    std::lock_guard lock(mutex_);
    std::erase_if(cancels_, [&](const GoalId& id) {
      if (!sent_before(id, now)) return false;
      if (!id.client().empty()) {
        cancel(id);
        return true;
      }
      std::vector<GoalId> running;
      {
        std::lock_guard running_lock(running_mutex_);
        running = running_;
      }
      for (const auto& r : running) cancel(r);
      return true;
    });
  }
  /// Calls `start(goal)` for each goal sent before the tick `now`, in the
  /// order they arrived; a goal for which it returns false is offered
  /// again on the next tick.
  template <class F> void goals_due(Nanos now, F&& start) {
    std::lock_guard lock(mutex_);
    std::erase_if(goals_, [&](const GoalT& g) {
      if (!sent_before(g.goal_id(), now)) return false;
      set_running(g.goal_id(), true);  // before start(): it may answer the goal at once
      if (start(g)) return true;
      set_running(g.goal_id(), false);
      return false;
    });
  }

  void send_result(ResultT r) {
    set_running(r.goal_id(), false);
    server_.send_result(std::move(r));
  }
  void publish_feedback(const FeedbackT& f) { server_.publish_feedback(f); }

 private:
  void set_running(const GoalId& id, bool running) {
    std::lock_guard lock(running_mutex_);
    // By client and seq: a result's stamp is not its goal's.
    std::erase_if(running_, [&](const GoalId& r) { return r.client() == id.client() && r.seq() == id.seq(); });
    if (running) running_.push_back(id);
  }

  // Before the server: its callbacks use them from its constructor on.
  std::mutex mutex_;
  std::vector<GoalT> goals_;
  std::vector<GoalId> cancels_;
  /// Of send_result, which a start() may call within goals_due.
  std::mutex running_mutex_;
  std::vector<GoalId> running_;  ///< started, not yet answered
  Server server_;
};

using PlanClient = ActionClient<tiago_msgs::msg::PlanGoal, tiago_msgs::msg::PlanFeedback, tiago_msgs::msg::PlanResult>;
using PlanServer = ActionServer<tiago_msgs::msg::PlanGoal, tiago_msgs::msg::PlanFeedback, tiago_msgs::msg::PlanResult>;
using NavigateClient =
    ActionClient<tiago_msgs::msg::NavigateGoal, tiago_msgs::msg::NavigateFeedback, tiago_msgs::msg::NavigateResult>;
using NavigateServer =
    ActionServer<tiago_msgs::msg::NavigateGoal, tiago_msgs::msg::NavigateFeedback, tiago_msgs::msg::NavigateResult>;
using ManipulateClient = ActionClient<tiago_msgs::msg::ManipulateGoal, tiago_msgs::msg::ManipulateFeedback,
                                      tiago_msgs::msg::ManipulateResult>;
using ManipulateServer = ActionServer<tiago_msgs::msg::ManipulateGoal, tiago_msgs::msg::ManipulateFeedback,
                                      tiago_msgs::msg::ManipulateResult>;
using NavigateLockstepServer = LockstepServer<tiago_msgs::msg::NavigateGoal, tiago_msgs::msg::NavigateFeedback,
                                              tiago_msgs::msg::NavigateResult>;
using ManipulateLockstepServer = LockstepServer<tiago_msgs::msg::ManipulateGoal, tiago_msgs::msg::ManipulateFeedback,
                                                tiago_msgs::msg::ManipulateResult>;

}  // namespace tiago::dds
