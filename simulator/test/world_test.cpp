#include "simulator/world.hpp"

#include "common/config.hpp"
#include "common/robot/robot_description.hpp"
#include "simulator/simulation.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace tiago::sim {
namespace {

const char* kKitchen = TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml";

/// Tiago's base (deploy/robots/tiago.yaml) and the body's top as the
/// simulator models it.
constexpr double kFootprint = 0.265, kBodyTop = 1.6;

std::string kitchen_text() {
  std::ifstream in(kKitchen);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The stock kitchen with `edit` applied to its YAML, as text.
template <class F> std::string kitchen_with(F edit) {
  YAML::Node n = YAML::Load(kitchen_text());
  edit(n);
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

/// The message of the ConfigError that parsing throws, or "" if it loads.
std::string error_of(const std::string& yaml) {
  try {
    parse_world(yaml, "w.yaml");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

/// A room with a counter (top at z = 0.9) and a wall, for small cases.
std::string room(const std::string& more) {
  return R"(
bounds: {min: [-3, -3], max: [3, 3]}
fixtures:
  - {name: counter, size: [0.6, 2.0, 0.9], position: [2.0, 0.0, 0.45]}
  - {name: wall, size: [0.2, 4.0, 2.0], position: [-2.5, 0.0, 1.0]}
)" + more;
}

TEST(World, KitchenLoadsWithItsWorktopsAndNoNoise) {
  const World w = load_world(kKitchen);
  ASSERT_EQ(w.worktops.size(), 2u);
  EXPECT_EQ(w.worktops[0], "counter_top") << "the east counter first";
  EXPECT_EQ(w.worktops[1], "north_counter_top");
  EXPECT_FALSE(w.sensor_noise);
  EXPECT_TRUE(w.motions.empty());
  ASSERT_EQ(w.chairs.size(), 6u);
  EXPECT_EQ(w.chairs[2].name, "chair_3");
  EXPECT_NO_THROW(validate_robot_start(w, kFootprint, kBodyTop));
}

TEST(World, ChairPartsAreTheChairsFixtures) {
  const World w = load_world(kKitchen);
  const auto parts = chair_parts(w.chair_shape, w.chairs[0]);
  ASSERT_EQ(parts.size(), 6u);
  EXPECT_EQ(parts[0].name, "chair_1_seat");
  EXPECT_EQ(parts[5].name, "chair_1_back");
  EXPECT_TRUE(parts[0].pose.isApprox(w.fixture("chair_1_seat").pose));
}

TEST(World, ParsesSensorNoiseAndMotions) {
  const World w = parse_world(kitchen_with([](YAML::Node& n) {
    n["sensor_noise"] = true;
    n["motions"] = YAML::Load("[{object: chair_3, start: 20.0, speed: 0.8, path: [[-0.18, -1.87], [0.5, -1.87], [0.5, -1.0]]}]");
  }));
  EXPECT_TRUE(w.sensor_noise);
  ASSERT_EQ(w.motions.size(), 1u);
  const Motion& m = w.motions[0];
  EXPECT_EQ(m.object, "chair_3");
  EXPECT_DOUBLE_EQ(m.start_s, 20.0);
  EXPECT_DOUBLE_EQ(m.speed_mps, 0.8);
  ASSERT_EQ(m.path.size(), 3u);
  EXPECT_TRUE(m.path[2].isApprox(Eigen::Vector2d(0.5, -1.0)));
}

TEST(World, RejectsAWorktopThatIsNoFixture) {
  const auto e = error_of(kitchen_with([](YAML::Node& n) { n["worktops"] = YAML::Load("[counter_top, moon]"); }));
  EXPECT_TRUE(has(e, "w.yaml: worktops[1]")) << e;
  EXPECT_TRUE(has(e, "'moon'")) << e;
}

TEST(World, RejectsNumbersThatAreNotFinite) {
  struct Case {
    std::string yaml, key, object;
  };
  const Case cases[] = {
      {"jars: [{name: j, position: [0, .nan, 0]}]", "jars[0].position", "'j'"},
      {"jars: [{name: j, position: [0, 0, 0], mass: .inf}]", "jars[0].mass", "'j'"},
      {"boxes: [{name: b, size: [0.1, 0.1, 0.1], position: [0, 0, 0], yaw: .nan}]", "boxes[0].yaw", "'b'"},
      {"fixtures: [{name: f, size: [1, 1, 1], position: [.inf, 0, 0.5]}]", "fixtures[0].position", "'f'"},
      {"fixtures: [{name: f, size: [1, 1, 1], position: [0, 0, 0.5], yaw: .inf}]", "fixtures[0].yaw", "'f'"},
      {"chairs: {places: [{name: c, x: -.inf, y: 0}]}", "chairs.places[0]", "'c'"},
      {"robot_start: {x: .nan, y: 0}", "robot_start", "robot"},
      {"robot_start: {x: 0, y: 0, yaw: .nan}", "robot_start.yaw", ""},
      {"bounds: {min: [-.inf, 0], max: [1, 1]}", "bounds.min", "bounds"},
      {"chairs: {places: [{name: c, x: 0, y: 0}]}\nmotions: [{object: c, start: 1, speed: 0.5, path: [[0, 0], [1, .inf]]}]",
       "motions[0].path[1]", "'c'"},
      {"chairs: {places: [{name: c, x: 0, y: 0}]}\nmotions: [{object: c, start: .nan, speed: 0.5, path: [[0, 0], [1, 0]]}]",
       "motions[0].start", "'c'"},
  };
  for (const auto& c : cases) {
    const auto e = error_of(c.yaml);
    EXPECT_TRUE(has(e, "w.yaml: " + c.key)) << c.yaml << "\n -> " << e;
    EXPECT_TRUE(has(e, c.object)) << c.yaml << "\n -> " << e;
  }
}

TEST(World, RejectsAJarInsideAWall) {
  const auto e = error_of(kitchen_with([](YAML::Node& n) {
    n["jars"][0]["position"] = YAML::Load("[2.30, 0.0, 0.889]");  // wall_east spans x 2.25..2.45
  }));
  EXPECT_TRUE(has(e, "w.yaml: jars[0].position")) << e;
  EXPECT_TRUE(has(e, "'honey_jar'")) << e;
  EXPECT_TRUE(has(e, "'wall_east'")) << e;
}

TEST(World, RejectsABoxInsideACabinet) {
  const auto e = error_of(kitchen_with([](YAML::Node& n) {
    n["boxes"][1]["position"] = YAML::Load("[1.95, 0.2, 0.3]");  // in counter_cabinet, on nothing either
  }));
  EXPECT_TRUE(has(e, "w.yaml: boxes[1].position")) << e;
  EXPECT_TRUE(has(e, "'cereal_box_2'")) << e;
  EXPECT_TRUE(has(e, "'counter_cabinet'")) << e;
}

TEST(World, AJarMaySinkTwoMillimetresIntoItsSupportAndNoMore) {
  auto jar_at = [](double z) {
    return room(fmt::format("jars: [{{name: j, radius: 0.045, height: 0.1, position: [2.0, 0.0, {}]}}]\n", z));
  };
  EXPECT_EQ(error_of(jar_at(0.9)), "");
  EXPECT_EQ(error_of(jar_at(0.899)), "") << "1 mm into the top, like the stock kitchen's jars";
  EXPECT_EQ(error_of(jar_at(0.905)), "") << "5 mm above: still resting within 1 cm";
  const auto e = error_of(jar_at(0.895));
  EXPECT_TRUE(has(e, "jars[0].position")) << e;
  EXPECT_TRUE(has(e, "'j'") && has(e, "'counter'")) << e;
}

TEST(World, RejectsAJarOrBoxThatStandsOnNothing) {
  auto e = error_of(room("jars: [{name: j, position: [0.0, 0.0, 0.5]}]\n"));
  EXPECT_TRUE(has(e, "w.yaml: jars[0].position")) << e;
  EXPECT_TRUE(has(e, "'j' stands on nothing")) << e;
  e = error_of(room("boxes: [{name: b, size: [0.1, 0.1, 0.2], position: [2.0, 0.0, 0.93]}]\n"));
  EXPECT_TRUE(has(e, "boxes[0].position") && has(e, "'b' stands on nothing")) << "3 cm above the counter: " << e;
  // Over the counter's edge: its centre is not above the top.
  e = error_of(room("jars: [{name: j, position: [1.68, 0.0, 0.9]}]\n"));
  EXPECT_TRUE(has(e, "stands on nothing")) << e;
  EXPECT_EQ(error_of(room("jars: [{name: j, position: [0.0, 0.0, 0.0]}]\n")), "") << "on the floor";
  EXPECT_EQ(error_of(room("jars: [{name: j, position: [0.0, 0.0, 0.008]}]\n")), "") << "within 1 cm of the floor";
}

TEST(World, RejectsObjectsThatOverlapEachOther) {
  auto e = error_of(room("jars: [{name: a, position: [2.0, 0.0, 0.9]}, {name: b, position: [2.05, 0.0, 0.9]}]\n"));
  EXPECT_TRUE(has(e, "w.yaml: jars[1].position")) << e;
  EXPECT_TRUE(has(e, "jar 'b' overlaps jar 'a'")) << e;
  e = error_of(room("jars: [{name: a, position: [2.0, 0.0, 0.9]}]\n"
                    "boxes: [{name: b, size: [0.08, 0.2, 0.3], position: [2.08, 0.0, 0.9], yaw: 0.5}]\n"));
  EXPECT_TRUE(has(e, "boxes[0].position") && has(e, "box 'b' overlaps jar 'a'")) << e;
  e = error_of(room("boxes: [{name: b1, size: [0.2, 0.2, 0.3], position: [2.0, 0.0, 0.9]},"
                    " {name: b2, size: [0.2, 0.2, 0.3], position: [2.0, 0.23, 0.9], yaw: 0.785}]\n"));
  EXPECT_TRUE(has(e, "box 'b2' overlaps box 'b1'")) << "the turned box's corner reaches in: " << e;
  EXPECT_EQ(error_of(room("jars: [{name: a, position: [2.0, 0.0, 0.9]}, {name: b, position: [2.0, 0.09, 0.9]}]\n")), "")
      << "touching is not overlapping";
}

TEST(World, RejectsMotionsThatAreNotAChairsPush) {
  const std::string chair = "chairs: {places: [{name: c, x: 0, y: 0}]}\n";
  struct Case {
    std::string motion, key, expect;
  };
  const Case cases[] = {
      {"{object: table, start: 1, speed: 0.5, path: [[0, 0], [1, 0]]}", "motions[0].object", "no chair named 'table'"},
      {"{object: c, start: 1, speed: 0, path: [[0, 0], [1, 0]]}", "motions[0].speed", "(0, 2]"},
      {"{object: c, start: 1, speed: 2.5, path: [[0, 0], [1, 0]]}", "motions[0].speed", "got 2.5"},
      {"{object: c, start: 1, speed: 0.5, path: [[0, 0]]}", "motions[0].path", "at least 2 points"},
      {"{object: c, start: 1, speed: 0.5, path: [[0, 0], [1, 0, 0]]}", "motions[0].path[1]", "a point [x, y]"},
      {"{object: c, start: 1, speed: 0.5, path: [[0.5, 0], [1, 0]]}", "motions[0].path[0]", "where the chair stands"},
      {"{object: c, start: -1, speed: 0.5, path: [[0, 0], [1, 0]]}", "motions[0].start", "at least 0 s"},
  };
  for (const auto& c : cases) {
    const auto e = error_of(room(chair + "motions: [" + c.motion + "]\n"));
    EXPECT_TRUE(has(e, "w.yaml: " + c.key)) << c.motion << "\n -> " << e;
    EXPECT_TRUE(has(e, c.expect)) << c.motion << "\n -> " << e;
  }
  EXPECT_EQ(error_of(room(chair + "motions: [{object: c, start: 10, speed: 2, path: [[0, 0], [1, 0]]}]\n")), "");
  const auto e = error_of(room("chairs: {enabled: false, places: [{name: c, x: 0, y: 0}]}\n"
                               "motions: [{object: c, start: 1, speed: 0.5, path: [[0, 0], [1, 0]]}]\n"));
  EXPECT_TRUE(has(e, "no chair named 'c'")) << "chairs that are switched off cannot move: " << e;
}

TEST(World, RobotStartInsideTheTableIsRejected) {
  const World w = parse_world(kitchen_with([](YAML::Node& n) {
    n["robot_start"] = YAML::Load("{x: -0.65, y: -1.43, yaw: 0}");
  }), "w.yaml");
  try {
    validate_robot_start(w, kFootprint, kBodyTop);
    FAIL() << "the robot stands in the table";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "robot_start");
    EXPECT_TRUE(has(e.what(), "w.yaml: robot_start")) << e.what();
    EXPECT_TRUE(has(e.what(), "'table_top'")) << e.what();
  }
  // Under the table top a robot lower than it would fit between the legs.
  EXPECT_NO_THROW(validate_robot_start(w, kFootprint, 0.5));
}

TEST(World, RobotStartInAChairOrABoxIsRejected) {
  World w = load_world(kKitchen);
  w.robot_start = {-0.18 + 0.4, -1.87, 0};  // 0.4 m from chair_3's centre: into its seat
  try {
    validate_robot_start(w, kFootprint, kBodyTop);
    FAIL() << "the robot stands in chair_3";
  } catch (const config::ConfigError& e) {
    EXPECT_TRUE(has(e.what(), "'chair_3_")) << e.what();
  }
  w = parse_world(room("boxes: [{name: crate, size: [0.4, 0.4, 0.4], position: [0.4, 0, 0]}]\n"), "w.yaml");
  try {
    validate_robot_start(w, kFootprint, kBodyTop);
    FAIL() << "the robot stands in the crate";
  } catch (const config::ConfigError& e) {
    EXPECT_TRUE(has(e.what(), "box 'crate'")) << e.what();
  }
  // Against the wall (x -2.6 .. -2.4): touching is allowed.
  w = parse_world(room("robot_start: {x: -2.135, y: 0}\n"), "w.yaml");
  EXPECT_NO_THROW(validate_robot_start(w, kFootprint, kBodyTop));
  w.robot_start.x = -2.14;  // 5 mm into it
  EXPECT_THROW(validate_robot_start(w, kFootprint, kBodyTop), config::ConfigError);
  EXPECT_THROW(validate_robot_start(w, 0, kBodyTop), std::invalid_argument);
}

TEST(World, TheSimulatorRefusesAStartInCollision) {
  World w = load_world(kKitchen);
  w.robot_start = {-0.65, -1.43, 0};
  try {
    Simulation s(w, robot::load_robot(TIAGO_SOURCE_DIR "/deploy/robots/tiago.yaml"));
    FAIL() << "the simulator started with the robot in the table";
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(e.key(), "robot_start");
    EXPECT_TRUE(has(e.what(), "'table_top'")) << e.what();
  }
}

TEST(UprightSolid, DistancesAndOverlaps) {
  using Kind = UprightSolid::Kind;
  const UprightSolid box{Kind::kBox, {0, 0}, {1.0, 0.5}, M_PI / 2, 0, 1};  // turned: 1 m in y, 0.5 m in x
  EXPECT_NEAR(horizontal_distance(box, {0.8, 0}), 0.3, 1e-12);
  EXPECT_NEAR(horizontal_distance(box, {0, 1.5}), 0.5, 1e-12);
  EXPECT_EQ(horizontal_distance(box, {0.2, 0.9}), 0.0);
  EXPECT_NEAR(horizontal_distance(box, {1.5, 2.0}), std::hypot(1.0, 1.0), 1e-12);
  const UprightSolid jar{Kind::kCylinder, {0.55, 0}, {0.1, 0.1}, 0, 0.5, 0.7};
  EXPECT_TRUE(overlaps(jar, box)) << "5 cm into the box's side";
  EXPECT_TRUE(overlaps(box, jar));
  EXPECT_FALSE(overlaps(UprightSolid{jar.kind, jar.centre, jar.half, 0, 1.0, 1.2}, box)) << "on top, touching";
  EXPECT_FALSE(overlaps(UprightSolid{jar.kind, {0.6, 0}, jar.half, 0, 0.5, 0.7}, box)) << "beside, touching";
  EXPECT_FALSE(overlaps(UprightSolid{jar.kind, {0.605, 0}, jar.half, 0, 0.5, 0.7}, box)) << "5 mm off";
  EXPECT_TRUE(overlaps(UprightSolid{jar.kind, {0.605, 0}, jar.half, 0, 0.5, 0.7}, box, 0.01)) << "closer than the gap";
  EXPECT_TRUE(overlaps(jar, UprightSolid{Kind::kCylinder, {0.7, 0}, {0.06, 0.06}, 0, 0.6, 0.9})) << "two cylinders";
  const UprightSolid diamond{Kind::kBox, {0, 1.0 + 0.3 * std::sqrt(2.0) - 0.01}, {0.3, 0.3}, M_PI / 4, 0, 1};
  EXPECT_TRUE(overlaps(diamond, box)) << "a corner 1 cm in";
  const UprightSolid apart{Kind::kBox, {0, 1.0 + 0.3 * std::sqrt(2.0) + 0.01}, {0.3, 0.3}, M_PI / 4, 0, 1};
  EXPECT_FALSE(overlaps(apart, box)) << "a corner 1 cm off";
}

}  // namespace
}  // namespace tiago::sim
