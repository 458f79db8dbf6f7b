// tiago_perception against tiago_sim, each a process: the head camera's
// frames in, one track per jar out, in the world frame. The test drives
// the arm and head in lockstep and judges by the world file.
#include "common/robot/kinematics.hpp"
#include "simulator/world.hpp"
#include "tests/support/lockstep_client.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <map>

namespace tiago {
namespace {

using namespace std::chrono_literals;

TEST(PerceptionInSimulator, FindsEachJarOnTheCounterOnceAndPlacesItWithin2cm) {
  const int domain = test::test_domain(53);
  const auto dir = std::filesystem::temp_directory_path() / ("perception_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  // The robot starts in the middle of the kitchen, facing the counter, far
  // enough back for the three jars to be whole in the picture (a jar cut by
  // its border is a partial sighting, which never joins a track).
  YAML::Node world = YAML::LoadFile(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  world["robot_start"]["x"] = 0.3;
  world["robot_start"]["y"] = 0.2;
  std::ofstream(dir / "world.yaml") << world;
  const auto sim_log = (dir / "sim.log").string(), perception_log = (dir / "perception.log").string();
  test::ChildProcess sim({TIAGO_SIM, "--world", (dir / "world.yaml").string(), "--wait-for", "2", "--duration", "60"},
                         test::dds_env(domain, "info"), sim_log);
  test::ChildProcess perception({TIAGO_PERCEPTION}, test::dds_env(domain, "info"), perception_log);
  test::LockstepClient client(domain);
  dds::Node node("perception_test", dds::NodeOptions{"shm", domain});
  auto detections = node.latest<tiago_msgs::msg::Detections>("detections", dds::Qos::latched());

  // The arm tucked out of the camera's view, the head tilted down.
  const robot::Kinematics k(robot::load_robot(robot::default_robot_file()));
  Eigen::VectorXd q = k.with_pose("tucked", k.neutral());
  q[k.joint_index("head_2_joint")] = -0.35;
  const std::vector<double> target(q.data(), q.data() + q.size());
  bool sent = false;
  ASSERT_TRUE(client.run(5.0, [&](double) {
    if (!sent) client.joints(k.joint_names(), target);
    sent = true;
  })) << test::read_file(sim_log) << test::read_file(perception_log);
  ASSERT_TRUE(test::eventually([&] { return detections->get().has_value(); }, 5s)) << test::read_file(perception_log);

  const auto latest = *detections->get();  // (a copy: get() returns a temporary)
  std::map<std::string, std::vector<tiago_msgs::msg::Detection>> jars;
  for (const auto& d : latest.detections())
    if (d.object_class() == "jar") jars[d.label()].push_back(d);
  for (const auto& j : sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml").jars) {
    SCOPED_TRACE(j.label);
    ASSERT_EQ(jars[j.label].size(), 1u) << "one track per jar";
    const auto& d = jars[j.label][0];
    const double error = std::hypot(d.position().x() - j.base.x(), d.position().y() - j.base.y());
    std::cout << j.label << ": " << 1e3 * error << " mm from the truth, " << d.sightings() << " sightings, sigma "
              << 1e3 * d.position_sigma() << " mm\n";
    EXPECT_LT(error, 0.02);
    EXPECT_GT(d.sightings(), 3u) << "sightings of every frame fused";
    EXPECT_GT(d.position().z(), j.base.z());
    EXPECT_LT(d.position().z(), j.base.z() + j.height);
  }
  EXPECT_EQ(jars.size(), 3u) << "no other jar";
  client.leave();
  sim.signal(SIGTERM);
  perception.signal(SIGTERM);
  EXPECT_EQ(perception.wait(10s), std::optional<int>(0)) << test::read_file(perception_log);
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0)) << test::read_file(sim_log);
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tiago
