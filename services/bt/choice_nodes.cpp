// The mission's choosing nodes: they decide from what the robot has seen
// (the configuration space, the detections) and what the deployment names
// (the places file) where to explore, where to look, where to stand and
// where to put a jar down. The reasoning is in frontiers, stand_points
// and place_spots (no DDS); this file reads the topics and logs the choice.
//
// - Explore [max_goals=25, min_length=0.25 m]: drives to the best frontier
//   (frontiers.hpp), through unseen floor, until none is left.
// - SearchJar [label, min_sightings=3, max_views=6, settle=1.5 s; out jar]:
//   succeeds when the camera has seen the jar often enough, else drives to
//   viewpoints facing parts of the worktops not looked at yet, up to
//   max_views of them ("no honey found after 6 views"); a part that
//   something detected hides from a viewpoint is not looked at from there.
// - StandPoint [target x;y;z, work=grasp|place; out pose x;y;yaw]: where to
//   stand so that the arm's plan for the work exists (stand_points.hpp).
// - PlaceSpot [out spot x;y;z, out pose]: a free spot on the placement
//   surface and where to stand to put the held jar there.
#include "common/dds/conversions.hpp"
#include "common/logging.hpp"
#include "services/bt/frontiers.hpp"
#include "services/bt/mission_nodes.hpp"
#include "services/bt/place_spots.hpp"
#include "services/bt/scene_objects.hpp"
#include "services/bt/sight.hpp"
#include "services/bt/stand_points.hpp"
#include "services/manipulation/arm_scene.hpp"
#include "services/manipulation/motion_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace tiago::bt {

namespace {

namespace Code = tiago_msgs::msg::ErrorCode_Constants;
namespace Mode = tiago_msgs::msg::NavigateGoal_Constants;
using Vec = std::vector<double>;

constexpr double kSameObject = 0.08;  ///< m: a detection this near a target is the target
constexpr double kJarRadius = 0.045;  ///< m, the world's jars
/// m: a cereal box's column, half its thickness: its half diagonal (0.11 m)
/// covered jars the variants stand 1 cm from its face; the height map
/// holds the faces the camera saw.
constexpr double kBoxRadius = 0.04;
constexpr double kBoxHeight = 0.30;   ///< m
constexpr double kArrivalSlack = 0.015;  ///< m added to the scene's margins when choosing a stand pose
/// m between the footprint and what the lidar saw, or a surface's edge, at
/// a stand pose in the configuration space's margin and on the straight
/// line to it: twice the lidar guard's stop margin, which must not stop
/// the approach.
constexpr double kCloseClearance = 0.04;

std::optional<grid::OccupancyGrid> cspace_of(const MissionContext& m) {
  const auto msg = m.settled(m.cspace);
  if (!msg) return std::nullopt;
  return dds::from_msg(*msg);
}

/// One navigation request at a time, for the nodes that make several.
class NavRequest {
 public:
  explicit NavRequest(MissionContext& m) : m_(m) {}
  void send(const Eigen::Vector3d& goal, bool final_heading, bool through_unknown) {
    cancel();
    tiago_msgs::msg::NavigateGoal g;
    g.mode(Mode::FOLLOW_PATH);
    g.goal().x(goal.x());
    g.goal().y(goal.y());
    g.goal().theta(goal.z());
    g.use_final_heading(final_heading);
    g.through_unknown(through_unknown);
    seq_ = m_.navigate->send(g, std::chrono::seconds(300), m_.lockstep, dds::Hold::kUntilAccepted);
  }
  /// The result's code and message once it is in.
  std::optional<std::pair<std::uint16_t, std::string>> poll() {
    if (!seq_) return std::nullopt;
    const auto r = m_.navigate->result(*seq_);
    if (!r || !dds::sent_before(r->goal_id(), m_.now)) return std::nullopt;
    m_.navigate->forget(*seq_);
    seq_.reset();
    return std::make_pair(r->error_code(), r->message());
  }
  void cancel() {
    if (!seq_) return;
    m_.navigate->cancel(*seq_, m_.lockstep);
    m_.navigate->forget(*seq_);
    seq_.reset();
  }

 private:
  MissionContext& m_;
  std::optional<std::uint64_t> seq_;
};

class Explore final : public StatefulAction {
 public:
  Explore(NodeConfig c, MissionContext& m) : StatefulAction(std::move(c)), m_(m), nav_(m) {}
  static PortList provided_ports() {
    return {input_port<int>("max_goals", 25, "frontiers driven to at most"),
            input_port<double>("min_length", 0.25, "m: shorter frontiers do not count"),
            input_port<double>("recheck", 1.0, "s between looks at whether the frontier driven to is still there")};
  }

 private:
  Status on_start() override {
    visited_.clear();
    goals_ = 0;
    started_ = now();
    config_.min_length = get_input<double>("min_length");
    return next();
  }

  std::vector<Frontier> frontiers() const {
    const auto cs = cspace_of(m_);
    const auto robot = m_.position();
    if (!cs || !robot) return {};
    auto fs = find_frontiers(*cs, *robot, config_);
    std::erase_if(fs, [&](const Frontier& f) {
      return std::any_of(visited_.begin(), visited_.end(),
                         [&](const Eigen::Vector2d& v) { return (v - f.goal).norm() < kVisited; });
    });
    return fs;
  }

  Status next() {
    const auto cs = cspace_of(m_);
    const auto robot = m_.position();
    // The first scans are on their way while the robot's own cell is unseen.
    const bool seen = cs && robot && cs->info.contains(cs->info.cell_of(*robot)) &&
                      cs->data[static_cast<std::size_t>(cs->info.index(cs->info.cell_of(*robot)))] >= 0;
    waiting_ = !seen;
    if (!seen) {
      if (now() - started_ < 5.0) return Status::kRunning;
      log::warn("bt: {}: cannot explore: {}", stamp(m_),
                !cs ? "no configuration space" : !robot ? "no pose" : "the robot's own cell is unseen in the map");
      return Status::kFailure;
    }
    const auto fs = frontiers();
    const auto map = m_.settled(m_.map);
    const double known = map ? known_fraction(*map) : 0.0;
    if (fs.empty()) {
      log::info("bt: {}: explored in {:.1f} s after {} frontiers: none of at least {:.2f} m is left that the robot "
                "can reach ({:.0f} % of the map's cells known)",
                stamp(m_), now() - started_, goals_, config_.min_length, 100 * known);
      return Status::kSuccess;
    }
    if (goals_ >= get_input<int>("max_goals")) {
      log::warn("bt: {}: exploration stopped after {} frontiers, {} left ({:.0f} % of the map's cells known)",
                stamp(m_), goals_, fs.size(), 100 * known);
      return Status::kSuccess;
    }
    const auto& f = fs.front();
    goal_ = f.goal;
    ++goals_;
    log::info("bt: {}: exploring frontier {} of {:.2f} m at ({:.2f}, {:.2f}): {:.1f} m^2 unseen near it, {:.1f} m "
              "away ({} frontiers left)",
              stamp(m_), goals_, f.length, f.goal.x(), f.goal.y(), f.gain, f.path, fs.size());
    nav_.send({goal_.x(), goal_.y(), 0.0}, false, true);
    last_check_ = now();
    return Status::kRunning;
  }

  Status on_running() override {
    if (waiting_) return next();
    if (const auto r = nav_.poll()) {
      visited_.push_back(goal_);
      if (r->first != Code::OK) log::warn("bt: {}: the frontier at ({:.2f}, {:.2f}) was not reached: {}", stamp(m_),
                                          goal_.x(), goal_.y(), r->second);
      return next();
    }
    if (now() - last_check_ >= get_input<double>("recheck")) {
      last_check_ = now();
      const auto fs = frontiers();
      const bool still = std::any_of(fs.begin(), fs.end(), [&](const Frontier& f) {
        return (f.goal - goal_).norm() < kVisited;
      });
      if (!still) {  // seen on the way: no need to get there
        nav_.cancel();
        visited_.push_back(goal_);
        return next();
      }
    }
    return Status::kRunning;
  }
  void on_halted() override { nav_.cancel(); }

  static constexpr double kVisited = 0.5;  ///< m: a frontier this near a goal driven to counts as that goal
  MissionContext& m_;
  NavRequest nav_;
  FrontierConfig config_;
  std::vector<Eigen::Vector2d> visited_;
  Eigen::Vector2d goal_{0, 0};
  int goals_{0};
  bool waiting_{false};  ///< for the first map: no request out
  double started_{0}, last_check_{0};
};

/// The detections as the choosing nodes read them.
std::vector<Sighting> sightings(const MissionContext& m) {
  std::vector<Sighting> out;
  if (const auto d = m.settled(m.detections))
    for (const auto& det : d->detections())
      out.push_back({det.label(), det.object_class() == "cereal_box",
                     Eigen::Vector3d(det.position().x(), det.position().y(), det.position().z())});
  return out;
}

ObjectSizes sizes(const MissionContext& m) {
  ObjectSizes s;
  s.jar_radius = kJarRadius;
  s.jar_height = m.jar_height;
  s.box_radius = kBoxRadius;
  s.box_height = kBoxHeight;
  s.same_object = kSameObject;
  return s;
}

/// The detections standing on a surface, which the camera cannot see
/// through: a cereal box by its half thickness (its yaw is not detected),
/// a jar by its radius.
std::vector<SightBlocker> sight_blockers(const MissionContext& m) {
  std::vector<SightBlocker> out;
  for (const auto& s : sightings(m)) {
    if (carried_away(m.targets.carried(), s.label)) continue;
    if (m.places->standing_on(s.position, (s.box ? kBoxHeight : m.jar_height) / 2))
      out.push_back({s.position.head<2>(), s.box ? kBoxRadius : kJarRadius});
  }
  return out;
}

/// The detection of `label` seen at least `min_sightings` times, as x;y;z.
std::optional<Vec> sighting(const MissionContext& m, const std::string& label, int min_sightings) {
  const auto d = m.settled(m.detections);
  if (!d) return std::nullopt;
  for (const auto& det : d->detections())
    if (det.label() == label && det.sightings() >= static_cast<std::uint32_t>(min_sightings))
      return jar_centre(m, det.position().x(), det.position().y(), det.position().z());
  return std::nullopt;
}

class SearchJar final : public StatefulAction {
 public:
  SearchJar(NodeConfig c, MissionContext& m) : StatefulAction(std::move(c)), m_(m), nav_(m) {}
  static PortList provided_ports() {
    return {input_port<std::string>("label", "the jar's colour label"),
            input_port<int>("min_sightings", 3, "fused sightings before the position is trusted"),
            input_port<int>("max_views", 6, "viewpoints driven to before giving up"),
            input_port<double>("settle", 1.5, "s looking from each viewpoint"),
            output_port<Vec>("jar", "x;y;z, world")};
  }

 private:
  Status on_start() override {
    views_ = 0;
    if (found()) return Status::kSuccess;
    if (samples_.empty()) samples_ = worktop_samples();
    return next_view();
  }

  bool found() {
    const auto label = get_input<std::string>("label");
    const auto at = sighting(m_, label, get_input<int>("min_sightings"));
    if (!at) return false;
    set_output("jar", *at);
    log::info("bt: {}: found {} at ({:.3f}, {:.3f}, {:.3f}){}", stamp(m_), label, (*at)[0], (*at)[1], (*at)[2],
              views_ > 0 ? fmt::format(" after {} views", views_) : "");
    return true;
  }

  /// Points over every worktop, every kSampleStep, that a view has to cover.
  std::vector<std::pair<Eigen::Vector2d, bool>> worktop_samples() const {
    std::vector<std::pair<Eigen::Vector2d, bool>> out;
    for (const auto* s : m_.places->with_role("worktop")) {
      const Eigen::Vector2d size = s->hi() - s->lo();
      const int nx = std::max(1, static_cast<int>(std::round(size.x() / kSampleStep)));
      const int ny = std::max(1, static_cast<int>(std::round(size.y() / kSampleStep)));
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i)
          out.emplace_back(s->lo() + Eigen::Vector2d((i + 0.5) * size.x() / nx, (j + 0.5) * size.y() / ny), false);
    }
    return out;
  }

  Status next_view() {
    const auto label = get_input<std::string>("label");
    const int budget = get_input<int>("max_views");
    if (views_ >= budget) {
      log::warn("bt: {}: no {} found after {} views", stamp(m_), label, views_);
      return Status::kFailure;
    }
    const auto cs = cspace_of(m_);
    const auto robot = m_.position();
    if (!cs || !robot) {
      log::warn("bt: {}: cannot search for {}: no configuration space or no pose", stamp(m_), label);
      return Status::kFailure;
    }
    const auto walk = walk_distances(*cs, *robot, 100, 0.5);
    // The nearest sample not looked at yet that a viewpoint sees.
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < samples_.size(); ++i)
      if (!samples_[i].second) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return (samples_[a].first - *robot).norm() < (samples_[b].first - *robot).norm();
    });
    StandConfig view;
    view.min_distance = 1.0;
    view.max_distance = 1.8;
    view.distance_step = 0.2;
    view.directions = 24;
    view.nearest_directions = 0;
    view.yaw_offsets = {0.0};
    view.back_off = 0.0;
    view.enough = 1;
    const auto blockers = sight_blockers(m_);
    for (std::size_t i : order) {
      const auto choice = choose_stand(*cs, walk, samples_[i].first, view,
                                       [&](const Eigen::Vector3d& pose, std::string& why) -> std::optional<double> {
                                         if (!hidden(pose.head<2>(), samples_[i].first, blockers, kSampleReach)) return 0.0;
                                         why = "something detected stands in the way";
                                         return std::nullopt;
                                       });
      if (!choice.best) {
        samples_[i].second = true;  // no floor to see it from
        continue;
      }
      view_ = choice.best->pose;
      ++views_;
      log::info("bt: {}: looking for {}: view {} of {} from ({:.2f}, {:.2f}, {:.2f}) at ({:.2f}, {:.2f})", stamp(m_),
                label, views_, budget, view_.x(), view_.y(), view_.z(), samples_[i].first.x(),
                samples_[i].first.y());
      nav_.send(view_, true, false);
      settling_ = false;
      return Status::kRunning;
    }
    log::warn("bt: {}: no {} found after {} views: every worktop has been looked at", stamp(m_), label, views_);
    return Status::kFailure;
  }

  /// Marks the samples in the camera's view from pose `v` as looked at,
  /// but those that something detected hides from there.
  void mark_seen(const Eigen::Vector3d& v) {
    const auto blockers = sight_blockers(m_);
    for (auto& [p, seen] : samples_) {
      const Eigen::Vector2d d = p - v.head<2>();
      const double off = std::abs(std::remainder(std::atan2(d.y(), d.x()) - v.z(), 2 * M_PI));
      if (d.norm() <= kViewRange && off <= kHalfFov && !hidden(v.head<2>(), p, blockers, kSampleReach)) seen = true;
    }
  }

  Status on_running() override {
    if (found()) {
      nav_.cancel();
      return Status::kSuccess;
    }
    if (!settling_) {
      const auto r = nav_.poll();
      if (!r) return Status::kRunning;
      if (r->first != Code::OK) {
        log::warn("bt: {}: the viewpoint was not reached: {}", stamp(m_), r->second);
        mark_seen(view_);  // whatever it was for, do not try it again
        return next_view();
      }
      settling_ = true;
      until_ = now() + get_input<double>("settle");
      return Status::kRunning;
    }
    if (now() < until_) return Status::kRunning;
    mark_seen(view_);
    return next_view();
  }
  void on_halted() override { nav_.cancel(); }

  /// m between worktop samples: less than a cereal box is wide, or the
  /// sample next to a jar behind a box is hidden from every floor there is
  /// and counts as looked at (level 2, seeds 4, 5 and 15: 0.3 m).
  static constexpr double kSampleStep = 0.15;
  /// m: a sample stands for a jar anywhere within half a step of it, so it
  /// is seen only where a jar that far out would be (level 2, seed 15: a
  /// sample 10 cm from jam_purple was in sight past a box that hid the jar).
  static constexpr double kSampleReach = kJarRadius + kSampleStep / 2;
  static constexpr double kViewRange = 2.2;   ///< m within which the camera makes out a jar
  static constexpr double kHalfFov = 0.45;    ///< rad, a little inside the camera's half field of view
  MissionContext& m_;
  NavRequest nav_;
  std::vector<std::pair<Eigen::Vector2d, bool>> samples_;  ///< shared by the jars: kept between runs of the node
  Eigen::Vector3d view_{0, 0, 0};
  int views_{0};
  bool settling_{false};
  double until_{0};
};

/// The scene the arm knows, as the manipulation service builds it: the
/// places file's surfaces, the lidar's map, and the objects detected on a
/// surface but the one at `target` (the jar to grasp; a spot to place on
/// has none).
manipulation::ArmScene scene_of(const MissionContext& m, const Eigen::Vector3d& target) {
  grid::GridInfo info;
  std::vector<std::int8_t> cells;
  if (const auto map = m.settled(m.map)) {
    auto g = dds::from_msg(*map);
    info = g.info;
    cells = std::move(g.data);
  }
  const auto objects = scene_objects(sightings(m), target, *m.places, m.targets.carried(), m.placed, sizes(m));
  // A wider margin round obstacles than the manipulation service's own:
  // the robot stops within a few centimetres and degrees of the pose chosen
  // here, and the arm's plan is made again from where it stops. Not over
  // surfaces: a horizontal grasp holds the forearm 1.6 cm above the
  // worktop, and the base's error does not change heights.
  manipulation::SceneConfig config;
  config.margin += kArrivalSlack;
  config.seen_margin += kArrivalSlack;
  manipulation::ArmScene scene(*m.places, info, cells, objects, config);
  if (const auto seen = m.settled(m.height_map)) {
    const auto g = dds::from_msg(*seen);
    scene.add_seen_heights(g.info, g.data, {target.head<2>()});
  }
  return scene;
}

/// The arm's check for a stand pose: the manipulation plan for the work
/// (grasp or place at `target`, world), from the carry pose, checked
/// against `scene` as the manipulation service will check it, must exist;
/// its cost is the plan's joint travel.
ReachCheck arm_check(const MissionContext& m, const manipulation::ArmScene& scene, const Eigen::Vector3d& target,
                     bool place) {
  return [&m, &scene, target, place](const Eigen::Vector3d& pose, std::string& why) -> std::optional<double> {
    const auto& k = m.ik->kinematics();
    const Eigen::VectorXd start =
        k.with_pose("tucked", Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k.joint_names().size())));
    const manipulation::BasePose base{pose.x(), pose.y(), pose.z()};
    // The arm arrives tucked: it must not touch anything standing there
    // (the tucked elbow reaches past the footprint, over a worktop's edge).
    const manipulation::ArmChecker arrival(
        *m.arm, scene, base,
        place ? std::optional<manipulation::HeldObject>(manipulation::HeldObject{kJarRadius, m.jar_height, m.task.grasp_pitch})
              : std::nullopt);
    if (const auto hit = arrival.check(start)) {
      why = "arriving tucked: " + manipulation::describe(*hit);
      return std::nullopt;
    }
    const auto plan =
        place ? manipulation::plan_place_from(*m.ik, *m.arm, scene, base, target,
                                              manipulation::HeldObject{kJarRadius, m.jar_height, m.task.grasp_pitch},
                                              start, m.task)
              : manipulation::plan_grasp_from(*m.ik, *m.arm, scene, base, target,
                                              manipulation::HeldObject{kJarRadius, m.jar_height}, start, m.task);
    if (plan.error != manipulation::TaskError::kOk) {
      why = plan.message;
      return std::nullopt;
    }
    return plan.cost;
  };
}

/// Whether the footprint with kCloseClearance, its centre at a point, is
/// clear of every cell of the lidar's `map` that is an obstacle or unseen,
/// and of every surface of the places file (the body above the base stays
/// within the footprint; the tucked arm is the reach check's).
FootprintCheck footprint_check(const grid::OccupancyGrid& map, const places::Places& places, double footprint) {
  return [&map, &places, r = footprint + kCloseClearance](const Eigen::Vector2d& p) {
    for (const auto& s : places.surfaces)
      if (s.distance(p) < r) return false;
    const double res = map.info.resolution;
    const int n = static_cast<int>(std::ceil(r / res)) + 1;
    const auto c = map.info.cell_of(p);
    for (int dy = -n; dy <= n; ++dy)
      for (int dx = -n; dx <= n; ++dx) {
        const grid::Cell q{c.x + dx, c.y + dy};
        if ((map.info.centre(q) - p).norm() - res / 2 >= r) continue;
        if (!map.info.contains(q)) return false;
        const int v = map[q];
        if (v < 0 || v >= 65) return false;  // the mapping's own threshold (occupied_from)
      }
    return true;
  };
}

/// What choosing a stand-point needs that is the same for every target:
/// the configuration space, the walk lengths from the robot over it, and
/// the lidar's map for the footprint check.
struct StandGround {
  grid::OccupancyGrid cspace;
  grid::Grid<float> walk;
  std::optional<grid::OccupancyGrid> map;
};

/// Logs why there is none.
std::optional<StandGround> stand_ground(const MissionContext& m) {
  auto cs = cspace_of(m);
  const auto robot = m.position();
  if (!cs || !robot) {
    log::warn("bt: {}: no configuration space or no pose to choose a stand-point with", stamp(m));
    return std::nullopt;
  }
  auto walk = walk_distances(*cs, *robot, 100, 0.5);
  const auto map_msg = m.settled(m.map);
  return StandGround{std::move(*cs), std::move(walk),
                     map_msg ? std::optional(dds::from_msg(*map_msg)) : std::nullopt};
}

/// A stand pose for `work` on `target`; logs the choice or why there is none.
std::optional<Stand> stand_for(const MissionContext& m, const StandGround& ground, const Eigen::Vector3d& target,
                               bool place, const StandConfig& config, bool quiet = false) {
  const auto scene = scene_of(m, target);
  const auto choice = choose_stand(
      ground.cspace, ground.walk, target.head<2>(), config, arm_check(m, scene, target, place),
      ground.map ? footprint_check(*ground.map, *m.places, m.ik->kinematics().description().base.footprint_radius)
                 : FootprintCheck{});
  const std::string what = place ? "an IK solution for the place" : "an IK solution for the grasp";
  if (!choice.best) {
    if (!quiet)
      log::warn("bt: {}: out of reach: {} at ({:.2f}, {:.2f}, {:.2f})", stamp(m), explain(choice, config, what),
                target.x(), target.y(), target.z());
    return std::nullopt;
  }
  if (!quiet)
    log::info("bt: {}: stand-point for the {} at ({:.2f}, {:.2f}): ({:.2f}, {:.2f}, {:.2f}), {:.1f} m away{}, arm "
              "{:.1f}; {} of {} candidates free, {} checked",
              stamp(m), place ? "place" : "grasp", target.x(), target.y(), choice.best->pose.x(),
              choice.best->pose.y(), choice.best->pose.z(), choice.best->walk,
              choice.best->closer > 0 ? fmt::format(" (the last {:.2f} m straight in)", choice.best->closer) : "",
              choice.best->arm, choice.free, choice.candidates, choice.checked);
  return choice.best;
}

Vec to_vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

void register_choice_nodes(Factory& f, MissionContext& m) {
  f.register_node<Explore>("Explore", std::ref(m));
  f.register_node<SearchJar>("SearchJar", std::ref(m));
  f.register_simple_action(
      "StandPoint",
      [&m](Node& n) {
        const auto t = sized(n, "target", n.get_input<Vec>("target"), 3, 3);
        const auto work = n.get_input<std::string>("work");
        if (work != "grasp" && work != "place")
          throw std::runtime_error(n.describe() + ": work must be grasp or place, not '" + work + "'");
        const auto ground = stand_ground(m);
        if (!ground) return Status::kFailure;
        const auto s = stand_for(m, *ground, {t[0], t[1], t[2]}, work == "place", StandConfig{});
        if (!s) return Status::kFailure;
        n.set_output("pose", to_vec(s->pose));
        n.set_output("approach", to_vec(s->approach));
        n.set_output("closer", s->closer);
        return Status::kSuccess;
      },
      {input_port<Vec>("target", "x;y;z, world"), input_port<std::string>("work", std::string("grasp"), "grasp or place"),
       output_port<Vec>("pose", "x;y;yaw, world"),
       output_port<Vec>("approach", "x;y;yaw, world: where to drive to, then `closer` m straight ahead to `pose`"),
       output_port<double>("closer", "m, 0 when `approach` is `pose`")});
  f.register_simple_action(
      "PlaceSpot",
      [&m](Node& n) {
        const auto& table = m.places->placement();
        const auto robot = m.position();
        if (!robot) return Status::kFailure;
        std::vector<SurfaceObstacle> obstacles;
        for (const auto& p : m.placed) obstacles.push_back({p, 0.045});
        if (const auto d = m.settled(m.detections))
          for (const auto& det : d->detections()) {
            const Eigen::Vector2d at(det.position().x(), det.position().y());
            if (!table.contains(at, -0.05)) continue;
            // A jar is a known cylinder; anything else gets a box's half-diagonal.
            const bool jar = det.label() == "honey" || det.label().rfind("jam", 0) == 0;
            obstacles.push_back({at, jar ? 0.045 : 0.12});
          }
        const auto spots = free_spots(table, obstacles, *robot);
        if (spots.empty()) {
          log::warn("bt: {}: {} is full: no spot {:.2f} m clear of the {} things on it", stamp(m), table.name, 0.06,
                    obstacles.size());
          return Status::kFailure;
        }
        const auto ground = stand_ground(m);
        if (!ground) return Status::kFailure;
        // A stand-point outside the cspace's margin beats any in it,
        // whatever their costs (stand_points.hpp): the spots' stands in the
        // margin are looked for only when no spot has one outside. Within a
        // round, a spot's poses are checked only while they could beat the
        // best stand so far.
        StandConfig c;
        c.max_checks = 12;
        c.enough = 2;
        std::optional<Stand> best;
        Eigen::Vector3d best_spot{0, 0, 0};
        for (const bool in_margin : {false, true}) {
          c.outside = !in_margin;
          c.inside = in_margin;
          for (const auto& p : spots) {
            c.beat = best ? best->cost : std::numeric_limits<double>::infinity();
            const Eigen::Vector3d spot(p.x(), p.y(), table.height);
            const auto s = stand_for(m, *ground, spot, true, c, true);
            if (s && (!best || s->cost < best->cost)) {
              best = s;
              best_spot = spot;
            }
          }
          if (best) break;
        }
        if (!best) {
          log::warn("bt: {}: out of reach: none of the {} free spots on {} has a stand-point with an IK solution "
                    "for the place",
                    stamp(m), spots.size(), table.name);
          return Status::kFailure;
        }
        m.placed.push_back(best_spot.head<2>());
        log::info("bt: {}: place spot ({:.2f}, {:.2f}) on {}, from ({:.2f}, {:.2f}, {:.2f}), {:.1f} m away",
                  stamp(m), best_spot.x(), best_spot.y(), table.name, best->pose.x(), best->pose.y(), best->pose.z(),
                  best->walk);
        n.set_output("spot", to_vec(best_spot));
        n.set_output("pose", to_vec(best->pose));
        n.set_output("approach", to_vec(best->approach));
        n.set_output("closer", best->closer);
        return Status::kSuccess;
      },
      {output_port<Vec>("spot", "x;y;z where the jar's base goes"), output_port<Vec>("pose", "x;y;yaw to stand at"),
       output_port<Vec>("approach", "x;y;yaw, world: where to drive to, then `closer` m straight ahead to `pose`"),
       output_port<double>("closer", "m, 0 when `approach` is `pose`")});
}

}  // namespace tiago::bt
