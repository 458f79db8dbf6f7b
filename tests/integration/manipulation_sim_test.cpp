// tiago_manipulation with tiago_perception and tiago_sim, each a process,
// and this test as the client, in lockstep: with the robot parked in front
// of the counter, one request per step finds the honey jar, grasps it,
// lifts it and puts it back; a grasp on empty air fails; requests that
// cannot be honoured are refused; cancelled grasps leave the jar as it was. The client uses
// only the detections; the test judges by the ground truth.
#include "common/dds/action.hpp"
#include "common/dds/lockstep.hpp"
#include "simulator/world.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <signal.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>

namespace tiago {
namespace {

using namespace std::chrono_literals;
namespace Code = tiago_msgs::msg::ErrorCode_Constants;
namespace Action = tiago_msgs::msg::ManipulateGoal_Constants;

tiago_msgs::msg::ManipulateGoal request(std::uint8_t action, const std::string& pose = "",
                                        const Eigen::Vector3d& at = Eigen::Vector3d::Zero()) {
  tiago_msgs::msg::ManipulateGoal g;
  g.action(action);
  g.pose_name(pose);
  g.target().x(at.x());
  g.target().y(at.y());
  g.target().z(at.z());
  return g;
}

TEST(ManipulationInSimulator, PicksTheDetectedJarAndPutsItBackUprightAndAGraspOnAirFails) {
  const int domain = test::test_domain(54);
  const auto dir = std::filesystem::temp_directory_path() / ("manipulation_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto kitchen = sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  const auto& honey = kitchen.jars[0];
  // Parked in front of the counter, facing the honey jar 0.62 m away.
  YAML::Node world = YAML::LoadFile(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml");
  world["robot_start"]["x"] = honey.base.x() - 0.62;
  world["robot_start"]["y"] = honey.base.y();
  std::ofstream(dir / "world.yaml") << world;
  const auto env = test::dds_env(domain, "info");
  const std::string build = TIAGO_BUILD_DIR;
  test::ChildProcess sim({build + "/simulator/tiago_sim", "--world", (dir / "world.yaml").string(), "--wait-for", "3",
                          "--duration", "200"},
                         env, (dir / "sim.log").string());
  test::ChildProcess perception({build + "/services/perception/tiago_perception"}, env,
                                (dir / "perception.log").string());
  test::ChildProcess manipulation({build + "/services/manipulation/tiago_manipulation"}, env,
                                  (dir / "manipulation.log").string());
  auto logs = [&] {
    std::string all;
    for (const char* f : {"sim.log", "perception.log", "manipulation.log"})
      all += std::string("---- ") + f + "\n" + test::read_file((dir / f).string());
    return all;
  };

  dds::Node node("manipulation_test", dds::NodeOptions{"shm", domain});
  auto detections = node.latest<tiago_msgs::msg::Detections>("detections", dds::Qos::latched());
  auto truth = node.latest<tiago_msgs::msg::GroundTruth>("sim/ground_truth", dds::Qos::reliable(5));
  auto gripper = node.latest<tiago_msgs::msg::GripperState>("gripper/state", dds::Qos::reliable(5));
  // The judge's contacts: of a robot part with anything but the grasped jar.
  std::mutex contacts_mutex;
  std::vector<std::string> touched;
  auto contacts = node.subscribe<tiago_msgs::msg::Contacts>(
      "sim/contacts", dds::Qos::reliable(100), [&](const tiago_msgs::msg::Contacts& m) {
        std::lock_guard lock(contacts_mutex);
        for (const auto& c : m.contacts())
          touched.push_back(c.robot_part() + " touched " + c.other() + " at z = " + std::to_string(c.position().z()));
      });
  std::atomic<bool> ready{false}, done{false};
  std::unique_ptr<dds::ManipulateClient> client;
  std::vector<std::pair<std::string, tiago_msgs::msg::ManipulateResult>> results;
  std::optional<Eigen::Vector3d> jar;  // from the detections
  std::optional<std::uint64_t> seq;
  int step = 0;
  std::string cancel_in;  // the phase (feedback) in which the test cancels the request under way
  double squeeze_after_cancel = -1;  // N, a second after the grasp cancelled in its lift
  double wait_until = 0;
  const double counter_top = honey.base.z();  // the surface the jar goes back on (the client's knowledge)
  std::unique_ptr<dds::LockstepParticipant> lockstep;
  lockstep = std::make_unique<dds::LockstepParticipant>(
      node, node.name(),
      [&](Nanos now) {
        if (!ready || done) return;
        const double t = to_seconds(now);
        if (seq && !cancel_in.empty()) {
          const auto f = client->feedback(*seq);
          if (f && f->phase() == cancel_in) {
            client->cancel(*seq, lockstep.get());
            cancel_in.clear();
          }
        }
        if (seq) {
          const auto r = client->result(*seq);
          if (!r || !dds::sent_before(r->goal_id(), now)) return;
          client->forget(*seq);
          seq.reset();
          cancel_in.clear();
          results.emplace_back(std::to_string(step), *r);
          ++step;
          wait_until = t + 1.0;  // a second for the camera to look, and the jar to settle
        }
        if (t < wait_until) return;
        auto send = [&](const tiago_msgs::msg::ManipulateGoal& g) {
          seq = client->send(g, 60s, lockstep.get(), dds::Hold::kUntilAccepted);
        };
        switch (step) {
          case 0: send(request(Action::NAMED_POSE, "tucked")); break;  // the arm out of the camera's view
          case 1: send(request(Action::NAMED_POSE, "look_at_counter")); break;
          case 2:
            if (const auto d = detections->get())
              for (const auto& det : d->detections())
                if (det.label() == "honey") jar = Eigen::Vector3d(det.position().x(), det.position().y(), det.position().z());
            if (!jar) {
              done = true;
              return;
            }
            {
              auto g = request(Action::GRASP, "", *jar);
              g.object_label("honey");  // the detection to take
              send(g);
            }
            break;
          case 3: send(request(Action::PLACE, "", {jar->x(), jar->y(), counter_top})); break;
          // Nothing there: 15 cm to the side and 12 cm up, the fingers clear
          // the jar by its margin. (20 cm to the side at its height the
          // elbow cannot clear the counter's edge from this pose: checked,
          // that grasp is unreachable.)
          case 4: send(request(Action::GRASP, "", *jar + Eigen::Vector3d(0, 0.15, 0.12))); break;
          // Requests that cannot be honoured as sent are refused, not read
          // as something else: a NaN target, a force beyond the fingers'.
          case 5: send(request(Action::GRASP, "", {jar->x(), NAN, jar->z()})); break;
          case 6: {
            auto g = request(Action::GRASP, "", *jar);
            g.max_force(40);
            send(g);
            break;
          }
          // A grasp that names its jar is honoured or refused: no detection
          // of that name, or the named one 20 cm from the target.
          case 7: {
            auto g = request(Action::GRASP, "", *jar);
            g.object_label("marmalade");
            send(g);
            break;
          }
          case 8: {
            auto g = request(Action::GRASP, "", *jar + Eigen::Vector3d(0, 0.2, 0));
            g.object_label("honey");
            send(g);
            break;
          }
          // Cancelled in its lift, a grasp stops there, the jar still held
          // (it is put back); cancelled closing, the fingers open and the arm
          // backs out the way it came, touching nothing on its way to the tuck.
          case 9:
            send(request(Action::GRASP, "", *jar));
            cancel_in = "lift";
            break;
          case 10:
            if (const auto g = gripper->get()) squeeze_after_cancel = std::min(g->left_force(), g->right_force());
            send(request(Action::PLACE, "", {jar->x(), jar->y(), counter_top}));
            break;
          case 11:
            send(request(Action::GRASP, "", *jar));
            cancel_in = "close";
            break;
          case 12: send(request(Action::NAMED_POSE, "tucked")); break;
          default:
            lockstep->hold();
            done = true;
        }
      },
      true, [&] { return ready && client->servers() > 0; });
  client = std::make_unique<dds::ManipulateClient>(node, "manipulate", *lockstep);
  ready = true;
  ASSERT_TRUE(test::eventually([&] { return done.load(); }, 200s)) << logs();
  ASSERT_TRUE(jar.has_value()) << "no honey jar in the detections\n" << logs();
  ASSERT_EQ(results.size(), 13u) << logs();
  for (int i = 0; i < 4; ++i) EXPECT_EQ(results[i].second.error_code(), Code::OK) << i << ": " << results[i].second.message();
  EXPECT_EQ(results[4].second.error_code(), Code::MANIP_GRASP_FAILED) << results[4].second.message();
  EXPECT_EQ(results[5].second.error_code(), Code::INVALID_GOAL) << results[5].second.message();
  EXPECT_EQ(results[5].second.message(), "the target is not finite");
  EXPECT_EQ(results[6].second.error_code(), Code::INVALID_GOAL) << results[6].second.message();
  EXPECT_EQ(results[6].second.message(), "max_force 40 N: expected 0 (the configured one) up to the fingers' limit, 16 N");
  EXPECT_EQ(results[7].second.error_code(), Code::INVALID_GOAL) << results[7].second.message();
  EXPECT_EQ(results[7].second.message().rfind("object_label 'marmalade': no detection has that label (seen: ", 0), 0u)
      << results[7].second.message();
  EXPECT_NE(results[7].second.message().find("honey"), std::string::npos) << results[7].second.message();
  EXPECT_EQ(results[8].second.error_code(), Code::INVALID_GOAL) << results[8].second.message();
  EXPECT_EQ(results[8].second.message().rfind("object_label 'honey' was seen at (", 0), 0u)
      << results[8].second.message();
  const auto& lift_cancelled = results[9].second;
  EXPECT_EQ(lift_cancelled.error_code(), Code::CANCELLED) << lift_cancelled.message();
  EXPECT_EQ(lift_cancelled.message(), "cancelled");
  EXPECT_GE(squeeze_after_cancel, 10.0) << "the fingers still squeeze a second later";
  EXPECT_EQ(results[10].second.error_code(), Code::OK) << "put back: " << results[10].second.message();
  const auto& close_cancelled = results[11].second;
  EXPECT_EQ(close_cancelled.error_code(), Code::CANCELLED) << close_cancelled.message();
  EXPECT_EQ(close_cancelled.message(), "cancelled; the arm backed out the way it came");
  EXPECT_LT(std::max(close_cancelled.left_force(), close_cancelled.right_force()), 1.0) << "the fingers let go";
  EXPECT_EQ(results[12].second.error_code(), Code::OK) << results[12].second.message();
  {
    std::lock_guard lock(contacts_mutex);
    for (const auto& t : touched) ADD_FAILURE() << t;
    EXPECT_TRUE(touched.empty()) << "the arm's moves are checked against the scene it knows";
  }
  std::cout << "grasp forces " << results[2].second.left_force() << " N, " << results[2].second.right_force()
            << " N; on air: " << results[4].second.message() << "\n";
  const auto latest = *truth->get();
  for (const auto& o : latest.objects()) {
    if (o.name() != honey.name) continue;
    const auto& p = o.pose();
    const Eigen::Quaterniond q(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z());
    const double tilt = std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
    const double moved = std::hypot(p.position().x() - honey.base.x(), p.position().y() - honey.base.y());
    std::cout << "the honey jar ends " << 1e3 * moved << " mm from where it stood, tilted " << tilt * 180 / M_PI
              << " degrees\n";
    EXPECT_LT(tilt, 5 * M_PI / 180) << "upright";
    EXPECT_LT(moved, 0.02);
    EXPECT_NEAR(p.position().z(), honey.base.z(), 0.005) << "on the counter";
  }
  lockstep->stop();
  client.reset();
  lockstep.reset();
  sim.signal(SIGTERM);
  for (auto* p : {&manipulation, &perception}) p->signal(SIGTERM);
  EXPECT_EQ(manipulation.wait(10s), std::optional<int>(0)) << logs();
  EXPECT_EQ(perception.wait(10s), std::optional<int>(0)) << logs();
  EXPECT_EQ(sim.wait(10s), std::optional<int>(0)) << logs();
  if (!HasFailure()) std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tiago
