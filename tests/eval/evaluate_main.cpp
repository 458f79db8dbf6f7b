// tiago_evaluate: the mission's judge, outside the robot. Listens to the
// simulator's ground truth for the whole run (path length, collisions),
// and when stopped writes result.json: each jar on the table, upright and
// apart, and the times.
#include "common/dds/conversions.hpp"
#include "common/dds/node.hpp"
#include "common/dds/sim_clock.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"
#include "tests/eval/mission_eval.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <mutex>

namespace {

std::vector<tiago::eval::ObjectPose> object_poses(const tiago_msgs::msg::GroundTruth& m) {
  std::vector<tiago::eval::ObjectPose> objects;
  for (const auto& o : m.objects()) {
    const auto& p = o.pose();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z()));
    T.rotate(Eigen::Quaterniond(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z()));
    objects.push_back({o.name(), T});
  }
  return objects;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_evaluate: judges a mission from rt/sim/ground_truth (never read by the robot): when stopped (SIGINT,\n"
      "SIGTERM) it writes a JSON file with each jar's place and whether it is on the table, upright (under 10\n"
      "degrees) and apart from the others, the simulation and wall time, the path driven and the collisions,\n"
      "and a lower bound on the time: the path at the base's top speed plus the joint motions (rt/joint_states)\n"
      "with the slowest joint at its speed limit. A run fails (with its reasons under `failures`) when a jar is\n"
      "not placed, when any robot part or a carried jar touched anything but the jar being grasped\n"
      "(rt/sim/contacts), when an object moved more than 2 cm or tipped more than 10 degrees while the robot\n"
      "was not carrying it, or when it reached --time-limit.\n"
      "Exit code 0 on success, 1 if not, 2 on bad arguments."};
  std::string out = "result.json", world_file;
  app.add_option("--out", out, "where to write the result")->capture_default_str();
  app.add_option("--world", world_file, "world file (default deploy/worlds/kitchen.yaml)")->check(CLI::ExistingFile);
  std::string robot_file = tiago::robot::default_robot_file().string();
  app.add_option("--robot", robot_file, "robot description (its speed limits)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  double time_limit = 0;
  app.add_option("--time-limit", time_limit,
                 "s of simulated time the run was given (the simulator's --duration): a run that reaches it fails "
                 "with reason time_limit; 0: none")
      ->check(CLI::NonNegativeNumber);
  bool print_lower_bound = false;
  app.add_flag("--print-lower-bound", print_lower_bound,
               "print the lower bound on the mission's time from the world file alone (s of simulated time: the "
               "straight lines at the base's top speed, shortened by the arm's reach, plus the fingers closing and "
               "opening on each jar) "
               "and exit");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_evaluate", [&] {
    const auto world = tiago::sim::load_world(world_file.empty() ? tiago::sim::default_world_file()
                                                                 : std::filesystem::path(world_file));
    const auto robot = tiago::robot::load_robot(robot_file);
    if (print_lower_bound) {
      fmt::print("{:.2f}\n", tiago::eval::lower_bound_before_run(world, robot));
      return 0;
    }
    std::mutex mutex;
    tiago::eval::MotionWatch watch;
    tiago::eval::StillWatch still;
    std::vector<tiago::eval::ContactRecord> contacts;
    std::optional<tiago_msgs::msg::GroundTruth> first, last;
    double path = 0;
    double joint_motion_s = 0;  // the least time for the joint motions seen
    std::optional<sensor_msgs::msg::JointState> last_joints;
    std::optional<std::chrono::steady_clock::time_point> wall_first, wall_last;
    tiago::dds::Node node("tiago_evaluate");
    auto sub = node.subscribe<tiago_msgs::msg::GroundTruth>(
        "sim/ground_truth", tiago::dds::Qos::reliable(5), [&](const tiago_msgs::msg::GroundTruth& m) {
          std::lock_guard lock(mutex);
          if (last) path += std::hypot(m.robot().position().x() - last->robot().position().x(),
                                       m.robot().position().y() - last->robot().position().y());
          if (!first) {
            first = m;
            wall_first = std::chrono::steady_clock::now();
          }
          watch.add(object_poses(m), m.held());
          const auto& q = m.robot().orientation();
          still.add_base(tiago::to_seconds(tiago::dds::from_msg(m.header().stamp())),
                         {m.robot().position().x(), m.robot().position().y(),
                          std::atan2(2 * (q.w() * q.z() + q.x() * q.y()), 1 - 2 * (q.y() * q.y() + q.z() * q.z()))});
          last = m;
          wall_last = std::chrono::steady_clock::now();
        });
    auto contacts_sub = node.subscribe<tiago_msgs::msg::Contacts>(
        "sim/contacts", tiago::dds::Qos::reliable(100), [&](const tiago_msgs::msg::Contacts& m) {
          std::lock_guard lock(mutex);
          for (const auto& c : m.contacts())
            contacts.push_back({tiago::to_seconds(tiago::dds::from_msg(c.stamp())), c.robot_part(), c.other(),
                                Eigen::Vector3d(c.position().x(), c.position().y(), c.position().z())});
        });
    auto joints_sub = node.subscribe<sensor_msgs::msg::JointState>(
        "joint_states", tiago::dds::Qos::sensor(), [&](const sensor_msgs::msg::JointState& m) {
          std::lock_guard lock(mutex);
          // A sample lost between two makes the straight difference: still a lower bound.
          if (last_joints && last_joints->name() == m.name())
            joint_motion_s +=
                tiago::eval::least_joint_motion_time(robot, m.name(), last_joints->position(), m.position());
          last_joints = m;
          still.add_joints(tiago::to_seconds(tiago::dds::from_msg(m.header().stamp())), m.position());
        });
    tiago::log::info(
        "tiago_evaluate: listening to rt/sim/ground_truth, rt/sim/contacts and rt/joint_states; writes {} when stopped",
        out);
    while (!tiago::shutdown::wait_for(std::chrono::seconds(30))) {
    }
    std::lock_guard lock(mutex);
    nlohmann::json j;
    if (!last) {
      j["success"] = false;
      j["error"] = "no ground truth was received: did the simulator run?";
    } else {
      const auto v = tiago::eval::judge(world, object_poses(*last));
      const double sim_time = tiago::to_seconds(tiago::dds::from_msg(last->header().stamp()));
      const auto moved = watch.moved();
      // The simulator stops at its duration, which is the limit.
      const bool over_time = time_limit > 0 && sim_time >= time_limit - 0.05;
      for (auto& c : contacts) c.robot_still = still.still(c.time_s);
      const auto why = tiago::eval::failures(v, world, last->collisions(), contacts, moved, over_time, time_limit);
      j["success"] = why.empty();
      j["failures"] = nlohmann::json::array();
      for (const auto& f : why) j["failures"].push_back({{"reason", f.reason}, {"detail", f.detail}});
      j["contacts"] = nlohmann::json::array();
      for (const auto& c : contacts)
        j["contacts"].push_back({{"time_s", c.time_s},
                                 {"robot_part", c.robot_part},
                                 {"other", c.other},
                                 {"robot_still", c.robot_still},
                                 {"position", {c.where.x(), c.where.y(), c.where.z()}}});
      j["moved_objects"] = nlohmann::json::array();
      for (const auto& m : moved)
        j["moved_objects"].push_back({{"name", m.name}, {"moved_m", m.moved_m}, {"tilt_deg", m.tilt_deg}});
      j["jars_placed"] = v.placed;
      j["jars_total"] = v.jars.size();
      for (const auto& jar : v.jars)
        j["jars"].push_back({{"name", jar.name},
                             {"position", {jar.position.x(), jar.position.y(), jar.position.z()}},
                             {"tilt_deg", jar.tilt_deg},
                             {"on_table", jar.on_surface},
                             {"upright", jar.upright},
                             {"apart", jar.apart},
                             {"placed", jar.placed()}});
      j["sim_time_s"] = sim_time;
      if (time_limit > 0) j["time_limit_s"] = time_limit;
      j["wall_time_s"] = std::chrono::duration<double>(*wall_last - *wall_first).count();
      j["distance_driven_m"] = path;
      const double top_speed = robot.base.max_wheel_speed * robot.base.wheel_radius;
      j["lower_bound_s"] = {{"drive", path / top_speed},
                            {"joints", joint_motion_s},
                            {"total", path / top_speed + joint_motion_s}};
      j["collisions"] = last->collisions();
    }
    std::ofstream f(out);
    f << j.dump(2) << "\n";
    if (!f) throw std::runtime_error("could not write " + out);
    if (j.value("success", false)) {
      tiago::log::info("tiago_evaluate: {}: success", out);
    } else {
      tiago::log::info("tiago_evaluate: {}: failed", out);
      for (const auto& f : j.value("failures", nlohmann::json::array()))
        tiago::log::info("tiago_evaluate:   {}: {}", f["reason"].get<std::string>(), f["detail"].get<std::string>());
    }
    return j.value("success", false) ? 0 : 1;
  });
}
