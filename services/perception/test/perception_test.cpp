// Perception on images from the simulator's own camera (tiago::sim_core in
// this process): the test places the robot and knows where the jars are;
// the code under test gets only the image, the depth, the camera's
// intrinsics and the pose that gps, compass and joint_states would give.
#include "services/perception/perception_config.hpp"
#include "services/perception/tracker.hpp"
#include "simulator/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

namespace tiago::perception {
namespace {

const std::string kWorld = TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml";

struct View {
  sim::RgbdImage image;
  CameraModel camera;
};

/// What the head camera sees with the base at (x, y, yaw), the arm tucked
/// and the head tilted down by `tilt` rad. (In the drive pose the arm
/// hides the left third of the picture.)
View look(double x, double y, double yaw, double tilt = 0.45, sim::World world = sim::load_world(kWorld)) {
  world.robot_start = {x, y, yaw};
  sim::Simulation s(world, robot::load_robot(robot::default_robot_file()));
  const auto& k = s.kinematics();
  Eigen::VectorXd q = k.with_pose("tucked", k.neutral());
  q[k.joint_index("head_2_joint")] = -tilt;
  std::vector<double> target(q.data(), q.data() + q.size());
  EXPECT_FALSE(s.command_joints(k.joint_names(), target, {}).has_value());
  for (int i = 0; i < 600 && (s.joints().positions() - q).norm() > 1e-4; ++i) s.step(0.01);
  EXPECT_LT((s.joints().positions() - q).norm(), 1e-3) << "the joints did not reach the pose";
  View v{s.camera_image(), {}};
  const auto& spec = s.description().camera;
  v.camera = pinhole(spec.width, spec.height, spec.horizontal_fov);
  // The camera's pose from what the robot knows: base pose and joints.
  v.camera.camera_in_world =
      k.base_link_in_world(s.base_pose().x, s.base_pose().y, s.base_pose().yaw) * k.pose(spec.frame, s.joints().positions());
  return v;
}

std::vector<Observation> observe(const View& v, const std::vector<ColourClass>& classes) {
  std::vector<Observation> out;
  for (const auto& b : segment({v.image.width, v.image.height, v.image.rgb.data()}, classes))
    if (auto o = locate(b, classes[b.class_index], v.image.depth.data(), v.camera)) out.push_back(*o);
  return out;
}

/// Where each jar's axis is, and its base height and top, by label.
struct JarTruth {
  Eigen::Vector2d axis;
  double bottom, top;
};
std::map<std::string, JarTruth> jar_truth() {
  std::map<std::string, JarTruth> t;
  for (const auto& j : sim::load_world(kWorld).jars)
    t[j.label] = {j.base.head<2>(), j.base.z(), j.base.z() + j.height};
  return t;
}

TEST(Perception, EachJarSeenFrom1mIsFoundWithin15mmAndAtItsCentreHeight) {
  const auto config = load_perception_config();
  for (const auto& [label, truth] : jar_truth()) {
    SCOPED_TRACE(label);
    // The camera about 1 m from the jar, facing it.
    const View probe = look(0, 0, 0);
    const double camera_ahead = probe.camera.camera_in_world.translation().x();
    const View v = look(truth.axis.x() - 1.0 - camera_ahead, truth.axis.y(), 0);
    std::optional<Observation> best;
    for (const auto& o : observe(v, config.classes))
      if (config.classes[o.class_index].label == label) best = o;
    ASSERT_TRUE(best.has_value()) << "not found";
    const double error = (best->position.head<2>() - truth.axis).norm();
    const double vertical = best->position.z() - (truth.bottom + truth.top) / 2;
    std::cout << label << ": horizontal error " << 1e3 * error << " mm, vertical " << 1e3 * vertical << " mm, sigma "
              << 1e3 * best->sigma << " mm, " << best->pixels << " px\n";
    EXPECT_LT(error, 0.015);
    // At the jar's centre, where a grasp holds it and from where a place
    // puts its foot down: 2.4 cm higher, a jar put back hit the counter.
    EXPECT_LT(std::abs(vertical), 0.005);
    EXPECT_GT(best->sigma, 0);
  }
}

TEST(Perception, EveryJarInViewIsFoundOnceAndNothingElseIsCalledAJar) {
  const auto config = load_perception_config();
  const auto truth = jar_truth();
  // In the middle of the kitchen, facing the counter: all three jars (two
  // at the picture's edges) and two of the cereal boxes are in the picture.
  const auto seen = observe(look(0.6, 0.2, 0.0, 0.35), config.classes);
  std::multiset<std::string> labels;
  for (const auto& o : seen) {
    const auto& c = config.classes[o.class_index];
    labels.insert(c.label);
    if (c.object_class != "jar") continue;
    ASSERT_TRUE(truth.count(c.label));
    EXPECT_LT((o.position.head<2>() - truth.at(c.label).axis).norm(), 0.02) << c.label;
  }
  for (const auto& [label, t] : truth) EXPECT_EQ(labels.count(label), 1u) << label;
  for (const char* box : {"cereal_yellow", "cereal_blue"}) EXPECT_EQ(labels.count(box), 1u) << box;
  EXPECT_EQ(labels.count("cereal_orange"), 0u) << "out of the picture";
}

TEST(Perception, AViewWithNoJarHasNoDetection) {
  const auto config = load_perception_config();
  // From the start, facing the west wall and the door.
  EXPECT_TRUE(observe(look(0, 0, M_PI), config.classes).empty());
  // And the floor just ahead.
  EXPECT_TRUE(observe(look(0, 0, M_PI / 2, 0.9), config.classes).empty());
}

Observation sighting(int class_index, const Eigen::Vector3d& position, double sigma) {
  Observation o;
  o.class_index = class_index;
  o.position = position;
  o.sigma = sigma;
  return o;
}

TEST(Tracker, ASightingNearATrackOfItsLabelJoinsItAndNarrowsIt) {
  Tracker t(0.08);
  const Observation a = sighting(0, {1.0, 0.0, 0.9}, 0.01);
  t.update({a}, 0.0);
  Observation b = a;
  b.position = {1.02, 0.0, 0.9};
  t.update({b}, 0.2);
  ASSERT_EQ(t.tracks().size(), 1u) << "one jar seen twice is one jar";
  EXPECT_NEAR(t.tracks()[0].position.x(), 1.01, 1e-9) << "equal weights: the mean";
  EXPECT_NEAR(t.tracks()[0].sigma, 0.01 / std::sqrt(2.0), 1e-9);
  EXPECT_EQ(t.tracks()[0].sightings, 2u);
  Observation other_label = a;
  other_label.class_index = 1;
  Observation far = a;
  far.position = {1.5, 0.0, 0.9};
  t.update({other_label, far}, 0.4);
  EXPECT_EQ(t.tracks().size(), 3u) << "another label, or beyond the gate, is another object";
}

TEST(Tracker, TheGateIsOnTheFloorForWhatIsSeenOfAnObjectSetsItsHeight) {
  Tracker t(0.08);
  const Observation top = sighting(0, {2.025, 0.413, 0.904}, 0.01);  // a box's upper part, over the counter's edge
  t.update({top}, 0.0);
  Observation whole = top;  // the whole box, from nearer: 14 cm higher
  whole.position = {2.024, 0.340, 1.040};
  t.update({whole}, 0.2);
  ASSERT_EQ(t.tracks().size(), 1u) << "7 cm apart on the floor: the same box";
  EXPECT_EQ(t.tracks()[0].sightings, 2u);
  // A jar in front cuts the box in two blobs: one joins the track, the other is no new box.
  Observation left = top, right = top;
  left.position = {2.025, 0.30, 1.0};
  right.position = {2.025, 0.38, 1.0};
  t.update({left, right}, 0.4);
  EXPECT_EQ(t.tracks().size(), 1u) << "one box seen in two pieces";
}

// The stock kitchen: cereal_yellow, seen whole at (2.024, 0.340), then its
// north part beside the honey jar at (2.025, 0.420), 8 cm away: with the
// jars' gate a second box, whose column blocked every grasp of jam_purple.
TEST(Tracker, ABoxSeenInPartIsTheSameBoxWithinItsHalfLength) {
  Tracker t(0.08, 3, {0.0, 0.10});  // class 1: a box, 0.20 m long
  const Observation whole = sighting(1, {2.024, 0.340, 1.040}, 0.004);
  t.update({whole}, 0.0);
  Observation part = whole;
  part.position = {2.025, 0.420, 0.902};
  part.sigma = 0.003;
  t.update({part}, 0.2);
  EXPECT_EQ(t.tracks().size(), 1u) << "one box";
  Observation jar = whole, jar_part = whole;
  jar.class_index = jar_part.class_index = 0;
  jar_part.position.y() += 0.08;
  t.update({jar}, 0.4);
  t.update({jar_part}, 0.6);
  EXPECT_EQ(t.tracks().size(), 3u) << "a jar keeps the common gate: 8 cm off is another jar";
}

/// The tracks of `tracker` by label, with how many there are of each.
std::multiset<std::string> track_labels(const Tracker& t, const std::vector<ColourClass>& classes) {
  std::multiset<std::string> out;
  for (const auto& tr : t.tracks()) out.insert(classes[tr.class_index].label);
  return out;
}

TEST(Tracker, AJarCarriedAwayIsForgottenOnceTheCameraSeesThroughWhereItStood) {
  const auto config = load_perception_config();
  Tracker tracker(config.track_gate, config.forget_after);
  auto fold = [&](const View& v, double t) {
    return tracker.update(observe(v, config.classes), t, [&](const Eigen::Vector3d& p) {
      return sees_through(v.image.depth.data(), v.camera, p, config.empty_beyond);
    });
  };
  // Facing the counter from 1.2 m: honey and jam_purple in view.
  const auto truth = jar_truth();
  const double x = truth.at("honey").axis.x() - 1.2, y = 0.6;
  const View with_honey = look(x, y, 0);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(fold(with_honey, 0.2 * i).empty());
  const auto before = track_labels(tracker, config.classes);
  ASSERT_EQ(before.count("honey"), 1u);
  ASSERT_EQ(before.count("jam_purple"), 1u);

  auto world = sim::load_world(kWorld);
  std::erase_if(world.jars, [](const auto& j) { return j.label == "honey"; });
  // Turned away from the counter, nothing is seen of it: nothing changes.
  const View away = look(x, y, M_PI, 0.45, world);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(fold(away, 1 + 0.2 * i).empty());
  EXPECT_EQ(track_labels(tracker, config.classes), before);
  // Facing it again, the camera sees the worktop where honey stood.
  const View without_honey = look(x, y, 0, 0.45, world);
  std::vector<Track> forgotten;
  for (int i = 0; i < config.forget_after; ++i) {
    EXPECT_TRUE(forgotten.empty()) << "forgotten after " << i << " images";
    forgotten = fold(without_honey, 2 + 0.2 * i);
  }
  ASSERT_EQ(forgotten.size(), 1u);
  EXPECT_EQ(config.classes[forgotten[0].class_index].label, "honey");
  auto after = before;
  after.erase(after.find("honey"));
  EXPECT_EQ(track_labels(tracker, config.classes), after) << "the jars still there keep their tracks";
}

TEST(Tracker, APartialSightingStartsATrackButNeverMovesOne) {
  Tracker t(0.08);
  Observation whole;
  whole.position = {1.0, 0.0, 0.9};
  whole.sigma = 0.003;
  t.update({whole}, 0.0);
  Observation cut = whole;
  cut.partial = true;
  cut.sigma = kPartialSigma;
  cut.position = {1.03, 0.0, 0.9};  // the jar in the fingers, lifted off its place
  t.update({cut}, 0.2);
  ASSERT_EQ(t.tracks().size(), 1u);
  EXPECT_EQ(t.tracks()[0].position, whole.position);
  EXPECT_EQ(t.tracks()[0].sightings, 1u);
  cut.position = {1.5, 0.0, 0.9};  // a jar only ever seen in part, behind another
  t.update({cut}, 0.4);
  ASSERT_EQ(t.tracks().size(), 2u);
  EXPECT_EQ(t.tracks()[1].position, cut.position);
}

TEST(Tracker, ATrackHiddenBehindSomethingNearerIsKept) {
  CameraModel camera = pinhole(8, 8, 1.0);
  camera.camera_in_world = Eigen::Isometry3d::Identity();  // looking along +x
  const Eigen::Vector3d jar(1.0, 0.0, 0.0);
  std::vector<float> near(64, 0.5f), far(64, 1.5f), none(64, NAN), just_behind(64, 1.05f);
  EXPECT_FALSE(sees_through(near.data(), camera, jar, 0.06)) << "something in front hides it";
  EXPECT_TRUE(sees_through(far.data(), camera, jar, 0.06)) << "the wall behind is seen";
  EXPECT_FALSE(sees_through(none.data(), camera, jar, 0.06)) << "no depth says nothing";
  EXPECT_FALSE(sees_through(just_behind.data(), camera, jar, 0.06)) << "within the jar's radius";
  EXPECT_FALSE(sees_through(far.data(), camera, {-1.0, 0.0, 0.0}, 0.06)) << "behind the camera";
  EXPECT_FALSE(sees_through(far.data(), camera, {1.0, 2.0, 0.0}, 0.06)) << "out of the picture";
}

TEST(Locate, TheBorderOrSomethingNearerBesideOrAboveMayCutABlob) {
  const CameraModel camera = pinhole(20, 20, 1.0);
  // A 6 x 6 blob in the middle at 1 m, the background at 2 m.
  Blob blob;
  blob.box = {7, 7, 6, 6};
  for (int v = 7; v < 13; ++v)
    for (int u = 7; u < 13; ++u) blob.pixels.push_back(v * 20 + u);
  std::vector<float> depth(400, 2.0f);
  for (int i : blob.pixels) depth[static_cast<std::size_t>(i)] = 1.0f;
  EXPECT_FALSE(cuts(blob, depth.data(), camera).any()) << "all of it in view";
  auto below = depth;
  for (int u = 7; u < 13; ++u) below[13 * 20 + u] = 0.9f;  // the surface it stands on, in front of its foot
  EXPECT_FALSE(cuts(blob, below.data(), camera).any()) << "what is below it does not hide it";
  auto left = depth;
  for (int v = 7; v < 13; ++v) left[static_cast<std::size_t>(v * 20 + 6)] = 0.6f;  // another jar in front
  EXPECT_TRUE(cuts(blob, left.data(), camera).any());
  auto above = depth;
  above[6 * 20 + 9] = 0.5f;  // the arm
  EXPECT_TRUE(cuts(blob, above.data(), camera).any());
  Blob at_border = blob;
  at_border.box.x = 0;
  for (auto& i : at_border.pixels) i -= 7;
  EXPECT_TRUE(cuts(at_border, depth.data(), camera).any()) << "cut by the image's edge";
  EXPECT_TRUE(cuts(blob, left.data(), camera).side);
  EXPECT_FALSE(cuts(blob, left.data(), camera).above);
  EXPECT_TRUE(cuts(blob, above.data(), camera).above);
  EXPECT_FALSE(cuts(blob, above.data(), camera).side);
}

// Level 2, seed 4: honey 5 cm behind a cereal box's side, seen past its
// edge from along the worktop. The box is beside the jar in the image, the
// whole jar in view: the sighting is whole. Seen from a little further
// round, the box hides 2 cm of it: partial.
TEST(Locate, SomethingBesideAJarHidesNoneOfItWhenItsWholeWidthIsSeen) {
  const Eigen::Vector2d eye(0, 0), axis(1.5, 0);
  const double r = 0.045;
  std::vector<Eigen::Vector2d> seen;
  for (int i = 0; i <= 40; ++i) {  // the arc that faces the eye, tangent point to tangent point
    const double reach = std::acos(r / axis.norm());
    const double a = M_PI - reach + 2 * reach * i / 40.0;
    seen.push_back(axis + r * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  const double pixel = 1.5 / 292.0;
  EXPECT_TRUE(spans_width(seen, axis, eye, r, 2 * pixel));
  std::vector<Eigen::Vector2d> cut;
  for (const auto& p : seen)
    if (p.y() < r - 0.02) cut.push_back(p);
  EXPECT_FALSE(spans_width(cut, axis, eye, r, 2 * pixel));
  EXPECT_FALSE(spans_width({}, axis, eye, r, 2 * pixel)) << "nothing seen";
}

TEST(PerceptionConfig, RejectsAFileWithoutClassesOrWithARepeatedLabel) {
  const auto dir = std::filesystem::temp_directory_path();
  std::ofstream(dir / "perception_empty.yaml") << "track_gate: 0.1\n";
  EXPECT_THROW(load_perception_config(dir / "perception_empty.yaml"), config::ConfigError);
  std::ofstream(dir / "perception_twice.yaml") << "classes:\n  - {label: honey}\n  - {label: honey}\n";
  EXPECT_THROW(load_perception_config(dir / "perception_twice.yaml"), config::ConfigError);
  std::ofstream(dir / "perception_hue.yaml") << "classes:\n  - {label: honey, hsv_min: [300, 0, 0]}\n";
  EXPECT_THROW(load_perception_config(dir / "perception_hue.yaml"), config::ConfigError);
}

}  // namespace
}  // namespace tiago::perception
