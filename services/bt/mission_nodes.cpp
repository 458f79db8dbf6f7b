#include "services/bt/mission_nodes.hpp"

#include "common/logging.hpp"

#include <algorithm>
#include <cmath>

namespace tiago::bt {

std::string stamp(const MissionContext& c) { return fmt::format("t = {:.1f} s", to_seconds(c.now)); }

std::optional<robot::PlanarPose> MissionContext::robot_pose() const {
  const auto p = pose ? pose->as_of(now - std::chrono::milliseconds(20)) : std::nullopt;
  if (!p) return std::nullopt;
  return p->pose;
}

std::optional<Eigen::Vector2d> MissionContext::position() const {
  const auto p = robot_pose();
  if (!p) return std::nullopt;
  return Eigen::Vector2d(p->x, p->y);
}

std::vector<double> jar_centre(const MissionContext& c, double x, double y, double z) {
  const places::Surface* s = c.places ? c.places->under({x, y}) : nullptr;
  return {x, y, s ? s->height + c.jar_height / 2 : z};
}

std::vector<double> sized(const Node& n, const std::string& port, const std::vector<double>& v, std::size_t lo,
                          std::size_t hi) {
  if (v.size() < lo || v.size() > hi)
    throw std::runtime_error(fmt::format("{}: port '{}' needs {} to {} numbers, got {}", n.describe(), port, lo, hi,
                                         v.size()));
  return v;
}

namespace {

namespace Code = tiago_msgs::msg::ErrorCode_Constants;
namespace Mode = tiago_msgs::msg::NavigateGoal_Constants;
namespace Action = tiago_msgs::msg::ManipulateGoal_Constants;
using namespace std::chrono_literals;
using Vec = std::vector<double>;


/// A node that runs one request of `Client` and succeeds if it ends OK.
template <class Client, class Goal>
class RequestNode : public StatefulAction {
 public:
  RequestNode(NodeConfig config, MissionContext& context, Client* MissionContext::*client)
      : StatefulAction(std::move(config)), context_(context), client_(context.*client) {}

 protected:
  virtual Goal goal() = 0;
  /// What the request's success tells the tree.
  virtual void on_done() {}
  /// After the request, whatever its end (halted too).
  virtual void on_end() {}
  /// Whether the request may be sent again when its server went away while
  /// serving it (SERVER_LOST): a restarted server then does it whole. Only
  /// for a request that ends in the same state from wherever it starts
  /// again: a pose to reach, not a distance to drive.
  virtual bool resendable() const { return false; }

  Status on_start() override {
    resent_ = 0;
    send();
    return Status::kRunning;
  }
  Status on_running() override {
    const auto r = client_->result(*seq_);
    if (!r || !dds::sent_before(r->goal_id(), context_.now)) return Status::kRunning;
    client_->forget(*seq_);
    seq_.reset();
    if (r->error_code() == Code::SERVER_LOST && resendable() && resent_ < kResends) {
      ++resent_;
      log::warn("bt: {}: {}: {}; sending it again ({} of {})", stamp(context_), name(), r->message(), resent_,
                kResends);
      send();
      return Status::kRunning;
    }
    const bool ok = r->error_code() == Code::OK;
    if (ok) on_done();
    on_end();
    if (ok) {
      log::info("bt: {}: {} done", stamp(context_), name());
      return Status::kSuccess;
    }
    log::warn("bt: {}: {} failed: {}", stamp(context_), name(), r->message());
    return Status::kFailure;
  }
  void on_halted() override {
    if (!seq_) return;
    client_->cancel(*seq_, context_.lockstep);
    client_->forget(*seq_);
    seq_.reset();
    on_end();
    log::info("bt: {}: {} halted", stamp(context_), name());
  }

  MissionContext& context_;

 private:
  static constexpr int kResends = 2;
  void send() {
    seq_ = client_->send(goal(), std::chrono::seconds(300), context_.lockstep, dds::Hold::kUntilAccepted);
  }
  Client* client_;
  std::optional<std::uint64_t> seq_;
  int resent_{0};
};

using NavigateNode = RequestNode<dds::NavigateClient, tiago_msgs::msg::NavigateGoal>;
using ManipulateNode = RequestNode<dds::ManipulateClient, tiago_msgs::msg::ManipulateGoal>;

class Navigate final : public NavigateNode {
 public:
  Navigate(NodeConfig c, MissionContext& m) : NavigateNode(std::move(c), m, &MissionContext::navigate) {}
  static PortList provided_ports() { return {input_port<Vec>("goal", "x;y or x;y;yaw, world frame")}; }

 private:
  bool resendable() const override { return true; }
  tiago_msgs::msg::NavigateGoal goal() override {
    const auto v = sized(*this, "goal", get_input<Vec>("goal"), 2, 3);
    tiago_msgs::msg::NavigateGoal g;
    g.mode(Mode::FOLLOW_PATH);
    g.goal().x(v[0]);
    g.goal().y(v[1]);
    g.use_final_heading(v.size() == 3);
    if (v.size() == 3) g.goal().theta(v[2]);
    return g;
  }
};

class TurnTo final : public NavigateNode {
 public:
  TurnTo(NodeConfig c, MissionContext& m) : NavigateNode(std::move(c), m, &MissionContext::navigate) {}
  static PortList provided_ports() { return {input_port<double>("yaw", "heading, rad")}; }

 private:
  bool resendable() const override { return true; }
  tiago_msgs::msg::NavigateGoal goal() override {
    tiago_msgs::msg::NavigateGoal g;
    g.mode(Mode::TURN_TO);
    g.goal().theta(get_input<double>("yaw"));
    return g;
  }
};

class DriveStraight final : public NavigateNode {
 public:
  DriveStraight(NodeConfig c, MissionContext& m) : NavigateNode(std::move(c), m, &MissionContext::navigate) {}
  static PortList provided_ports() { return {input_port<double>("distance", "m, negative backs up")}; }

 private:
  tiago_msgs::msg::NavigateGoal goal() override {
    tiago_msgs::msg::NavigateGoal g;
    g.mode(Mode::DRIVE_STRAIGHT);
    g.distance(get_input<double>("distance"));
    return g;
  }
};

tiago_msgs::msg::ManipulateGoal manipulate(std::uint8_t action, const Vec& at = {0, 0, 0}, const std::string& pose = "") {
  tiago_msgs::msg::ManipulateGoal g;
  g.action(action);
  g.pose_name(pose);
  g.target().x(at[0]);
  g.target().y(at[1]);
  g.target().z(at[2]);
  return g;
}

class ArmPose final : public ManipulateNode {
 public:
  ArmPose(NodeConfig c, MissionContext& m) : ManipulateNode(std::move(c), m, &MissionContext::manipulate) {}
  static PortList provided_ports() { return {input_port<std::string>("pose", "a named pose of the robot file")}; }

 private:
  bool resendable() const override { return true; }
  tiago_msgs::msg::ManipulateGoal goal() override {
    return manipulate(Action::NAMED_POSE, {0, 0, 0}, get_input<std::string>("pose"));
  }
};

class Grasp final : public ManipulateNode {
 public:
  Grasp(NodeConfig c, MissionContext& m) : ManipulateNode(std::move(c), m, &MissionContext::manipulate) {}
  static PortList provided_ports() {
    return {input_port<Vec>("target", "x;y;z of the jar, world frame"),
            input_port<std::string>("label", "",
                                    "the jar's detection: manipulation takes that one (object_label), and the "
                                    "tree records it in the hand")};
  }

 private:
  tiago_msgs::msg::ManipulateGoal goal() override {
    target_ = sized(*this, "target", get_input<Vec>("target"), 3, 3);
    context_.grasping = MissionContext::Held{get_input<std::string>("label"),
                                             {target_[0], target_[1], target_[2] - context_.jar_height / 2},
                                             context_.robot_pose()};
    auto g = manipulate(Action::GRASP, target_);
    g.object_label(context_.grasping->label);
    return g;
  }
  void on_done() override { context_.held = context_.grasping; }
  void on_end() override { context_.grasping.reset(); }
  Vec target_;
};

class Place final : public ManipulateNode {
 public:
  Place(NodeConfig c, MissionContext& m) : ManipulateNode(std::move(c), m, &MissionContext::manipulate) {}
  static PortList provided_ports() {
    return {input_port<Vec>("target", "x;y;z where the jar's base goes, world frame")};
  }

 private:
  tiago_msgs::msg::ManipulateGoal goal() override {
    return manipulate(Action::PLACE, sized(*this, "target", get_input<Vec>("target"), 3, 3));
  }
  void on_done() override { context_.held.reset(); }
};

class PutBack final : public ManipulateNode {
 public:
  PutBack(NodeConfig c, MissionContext& m) : ManipulateNode(std::move(c), m, &MissionContext::manipulate) {}

 private:
  Status on_start() override {
    if (!context_.held) {
      log::warn("bt: {}: {} failed: the hand is empty", stamp(context_), name());
      return Status::kFailure;
    }
    const auto& at = context_.held->base;
    log::info("bt: {}: putting {} back at ({:.2f}, {:.2f}, {:.3f})", stamp(context_), context_.held->label, at[0],
              at[1], at[2]);
    return ManipulateNode::on_start();
  }
  tiago_msgs::msg::ManipulateGoal goal() override { return manipulate(Action::PLACE, context_.held->base); }
  void on_done() override { context_.held.reset(); }
};

class Release final : public ManipulateNode {
 public:
  Release(NodeConfig c, MissionContext& m) : ManipulateNode(std::move(c), m, &MissionContext::manipulate) {}

 private:
  tiago_msgs::msg::ManipulateGoal goal() override { return manipulate(Action::RELEASE); }
  void on_done() override { context_.held.reset(); }
};

class FindJar final : public StatefulAction {
 public:
  FindJar(NodeConfig c, MissionContext& m) : StatefulAction(std::move(c)), context_(m) {}
  static PortList provided_ports() {
    return {input_port<std::string>("label", "the jar's colour label"),
            input_port<int>("min_sightings", 3, "fused sightings before the position is trusted"),
            input_port<double>("timeout", 5.0, "s of simulation time"), output_port<Vec>("jar", "x;y;z, world")};
  }

 private:
  Status on_start() override {
    start_ = now();
    return on_running();
  }
  Status on_running() override {
    const auto label = get_input<std::string>("label");
    if (const auto d = context_.settled(context_.detections)) {
      const auto latest = *d;
      for (const auto& det : latest.detections()) {
        if (det.label() != label || det.sightings() < static_cast<std::uint32_t>(get_input<int>("min_sightings")))
          continue;
        set_output("jar", jar_centre(context_, det.position().x(), det.position().y(), det.position().z()));
        log::info("bt: {}: found {} at ({:.3f}, {:.3f}, {:.3f})", stamp(context_), label, det.position().x(),
                  det.position().y(), det.position().z());
        return Status::kSuccess;
      }
    }
    if (now() - start_ > get_input<double>("timeout")) {
      log::warn("bt: {}: no {} in sight", stamp(context_), label);
      return Status::kFailure;
    }
    return Status::kRunning;
  }
  void on_halted() override {}
  MissionContext& context_;
  double start_{0};
};

class Wait final : public StatefulAction {
 public:
  using StatefulAction::StatefulAction;
  static PortList provided_ports() { return {input_port<double>("seconds", "s of simulation time")}; }

 private:
  Status on_start() override {
    until_ = now() + get_input<double>("seconds");
    return Status::kRunning;
  }
  Status on_running() override { return now() >= until_ ? Status::kSuccess : Status::kRunning; }
  void on_halted() override {}
  double until_{0};
};

/// After `wait` s of simulation time, succeeds if enough of the newest map is
/// known. A fixed wait, not the first map's arrival: when that arrives is up
/// to DDS, and the tree must take the same branch in every run.
class MapKnown final : public StatefulAction {
 public:
  MapKnown(NodeConfig c, MissionContext& m) : StatefulAction(std::move(c)), context_(m) {}
  static PortList provided_ports() {
    return {input_port<double>("min_known", 0.5, "fraction of the map's cells that must be known (free or occupied)"),
            input_port<double>("wait", 0.5, "s of simulation time before it looks at the map")};
  }

 private:
  Status on_start() override {
    start_ = now();
    return on_running();
  }
  Status on_running() override {
    if (now() - start_ < get_input<double>("wait")) return Status::kRunning;
    const auto map = context_.settled(context_.map);
    const double known = map ? known_fraction(*map) : 0.0, needed = get_input<double>("min_known");
    log::info("bt: {}: {:.0f} % of the map is known, {:.0f} % needed{}", stamp(context_), 100 * known, 100 * needed,
              known >= needed ? "" : ": mapping first");
    return known >= needed ? Status::kSuccess : Status::kFailure;
  }
  void on_halted() override {}
  MissionContext& context_;
  double start_{0};
};

}  // namespace

std::optional<double> grip_stand(const robot::PlanarPose& now, const robot::PlanarPose& gripped,
                                 const GripStandSlack& slack) {
  const Eigen::Vector2d heading(std::cos(now.yaw), std::sin(now.yaw));
  const Eigen::Vector2d to(gripped.x - now.x, gripped.y - now.y);
  const double along = heading.dot(to), sideways = std::abs(heading.x() * to.y() - heading.y() * to.x());
  const double turned = std::abs(std::remainder(gripped.yaw - now.yaw, 2 * M_PI));
  if (sideways > slack.sideways || turned > slack.heading || std::abs(along) > slack.along) return std::nullopt;
  return along;
}

double known_fraction(const nav_msgs::msg::OccupancyGrid& map) {
  const auto& cells = map.data();
  if (cells.empty()) return 0.0;
  const auto unknown = std::count(cells.begin(), cells.end(), static_cast<char>(-1));
  return 1.0 - static_cast<double>(unknown) / static_cast<double>(cells.size());
}

namespace {

std::optional<Checkpoint::Jar> to_jar(const std::optional<MissionContext::Held>& h) {
  if (!h) return std::nullopt;
  Checkpoint::Jar j{h->label, h->base, std::nullopt};
  if (h->robot) j.robot = std::array{h->robot->x, h->robot->y, h->robot->yaw};
  return j;
}

std::optional<MissionContext::Held> to_held(const std::optional<Checkpoint::Jar>& j) {
  if (!j) return std::nullopt;
  MissionContext::Held h{j->label, j->base, std::nullopt};
  if (j->robot) h.robot = robot::PlanarPose{(*j->robot)[0], (*j->robot)[1], (*j->robot)[2]};
  return h;
}

}  // namespace

Checkpoint checkpoint_of(const MissionContext& c) {
  Checkpoint k{c.targets.carried(), c.targets.given_up(), {}, to_jar(c.held),
               to_jar(c.grasping ? c.grasping : c.maybe_held)};
  for (const auto& p : c.placed) k.placed.push_back({p.x(), p.y()});
  return k;
}

void resume(MissionContext& c, const Checkpoint& saved) {
  for (const auto& t : saved.carried) c.targets.carried(t);
  for (const auto& t : saved.given_up) c.targets.given_up(t);
  for (const auto& p : saved.placed) c.placed.emplace_back(p[0], p[1]);
  c.held = to_held(saved.held);
  c.maybe_held = to_held(saved.grasping);
}

void register_mission_nodes(Factory& f, MissionContext& m) {
  f.register_node<Navigate>("Navigate", std::ref(m));
  f.register_node<TurnTo>("TurnTo", std::ref(m));
  f.register_node<DriveStraight>("DriveStraight", std::ref(m));
  f.register_node<ArmPose>("ArmPose", std::ref(m));
  f.register_node<Grasp>("Grasp", std::ref(m));
  f.register_node<Place>("Place", std::ref(m));
  f.register_node<Release>("Release", std::ref(m));
  f.register_node<PutBack>("PutBack", std::ref(m));
  f.register_simple_condition(
      "Holding",
      [&m](Node& n) {
        if (m.maybe_held) {
          const auto fingers = m.settled(m.gripper);
          const double squeeze = fingers ? std::min(fingers->left_force(), fingers->right_force()) : 0.0;
          if (squeeze >= m.task.force_threshold) m.held = m.maybe_held;
          log::info("bt: {}: after the restart, {} is {}in the hand (the fingers squeeze {:.1f} N)", stamp(m),
                    m.maybe_held->label, m.held ? "" : "not ", squeeze);
          m.maybe_held.reset();
        }
        const auto label = n.get_input<std::string>("label");
        return m.held && (label.empty() || m.held->label == label);
      },
      {input_port<std::string>("label", "", "the jar's label; empty: any")});
  f.register_simple_action(
      "GripStand",
      [&m](Node& n) {
        const auto now = m.robot_pose();
        if (!m.held || !m.held->robot || !now) return Status::kFailure;
        const auto back_in = grip_stand(*now, *m.held->robot, GripStandSlack{});
        if (!back_in) {
          log::info("bt: {}: not in line with where {} was gripped", stamp(m), m.held->label);
          return Status::kFailure;
        }
        n.set_output("back_in", *back_in);
        return Status::kSuccess;
      },
      {output_port<double>("back_in", "m to drive straight (negative backs up) to the stand of the grip")});
  f.register_node<FindJar>("FindJar", std::ref(m));
  f.register_simple_action(
      "Say",
      [&m](Node& n) {
        const auto what = n.get_input<std::string>("what");
        log::info("bt: {}: {}{}{}", stamp(m), n.get_input<std::string>("message"), what.empty() ? "" : " ", what);
        return Status::kSuccess;
      },
      {input_port<std::string>("message", "the progress line"),
       input_port<std::string>("what", std::string(), "appended to it: a {key}, say")});
  f.register_node<Wait>("Wait");
  f.register_node<MapKnown>("MapKnown", std::ref(m));
  register_target_nodes(f, m.targets);
  register_choice_nodes(f, m);
}

}  // namespace tiago::bt
