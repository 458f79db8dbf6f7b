// tiago_bt: runs a mission tree (BehaviorTree.CPP v4 XML) against the
// services, ticking it once per simulation tick, in lockstep.
#include "common/dds/node.hpp"
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/shutdown.hpp"
#include "services/bt/mission_nodes.hpp"

#include <atomic>
#include <condition_variable>

int main(int argc, char** argv) {
  CLI::App app{
      "tiago_bt: runs a behaviour tree (BehaviorTree.CPP v4 XML, e.g. services/bt/trees/three_jars.xml) whose\n"
      "nodes call rt/navigate and rt/manipulate and read rt/detections, one tick per simulation tick.\n"
      "Exit code 0 if the tree succeeds and gave up no target (TargetGivenUp), 1 if it fails, gave up a\n"
      "target, ran past --limit or was stopped, 2 on a bad tree or arguments. The last line says how many\n"
      "targets were carried: 'tiago_bt: carried 2 of 3 targets (gave up: jam_purple)'.\n"
      "With --checkpoint FILE it writes its progress there, and a tiago_bt started again on that file\n"
      "(compose restarts one that died) takes the mission up where it was.\n"
      "Domain from TIAGO_DOMAIN_ID, transport from TIAGO_DDS_PROFILE (default shm)."};
  std::string tree_file;
  double limit = 1200;
  bool free_running = false;
  std::string places_file = tiago::places::default_places_file().string();
  std::string robot_file;
  std::string checkpoint_file;
  app.add_option("tree", tree_file, "the tree's XML file")->required()->check(CLI::ExistingFile);
  app.add_option("--limit", limit, "s of simulation time before the tree is halted and fails")->capture_default_str();
  app.add_flag("--no-lockstep", free_running, "do not take part in the simulator's lockstep");
  app.add_option("--places", places_file, "the room's surfaces (worktops, the placement table)")
      ->capture_default_str()->check(CLI::ExistingFile);
  app.add_option("--robot", robot_file, "robot description (default: deploy/robots/tiago.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--checkpoint", checkpoint_file,
                 "JSON file of the mission's progress (targets carried, spots used, the jar in the hand): written "
                 "as it changes, and resumed from if it exists at start");
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("tiago_bt", [&] {
    namespace dds = tiago::dds;
    namespace bt = tiago::bt;
    namespace log = tiago::log;
    using tiago::Nanos;
    using tiago::to_seconds;
    namespace shutdown = tiago::shutdown;
    // Said once every DDS entity is gone, so that it is the log's last line.
    std::string last_line;
    const int code = [&] {
      dds::Node node("tiago_bt");
      std::atomic<bool> ready{false};
      std::mutex mutex;
      std::condition_variable cv;
      std::optional<bt::Status> outcome;
      std::unique_ptr<bt::Tree> tree;
      bt::MissionContext context;
      const auto places = tiago::places::load_places(places_file);
      const auto robot = tiago::robot::load_robot(robot_file.empty() ? tiago::robot::default_robot_file()
                                                                     : std::filesystem::path(robot_file));
      const tiago::robot::Kinematics kinematics(robot);
      const tiago::manipulation::IkSolver ik(kinematics);
      const tiago::manipulation::ArmModel arm(kinematics);
      context.places = &places;
      context.ik = &ik;
      context.arm = &arm;
      // Eight stamps span dds::kSettled and a period of each (the maps come
      // every 0.25 s, the detections every 0.5 s); gripper/state comes every
      // 0.01 s and needs 51 (with 8, a jar in the hand read as 0 N after a
      // restart); the pose keeps a second.
      constexpr std::size_t kKept = 8;
      constexpr std::size_t kGripperKept = 64;
      dds::History<tiago_msgs::msg::Detections> detections(node, "detections", dds::Qos::latched(), kKept);
      const dds::PoseSource pose(node, robot);
      dds::History<nav_msgs::msg::OccupancyGrid> map(node, "map", dds::Qos::latched(), kKept);
      dds::History<nav_msgs::msg::OccupancyGrid> cspace(node, "cspace", dds::Qos::latched(), kKept);
      dds::History<nav_msgs::msg::OccupancyGrid> height_map(node, "height_map", dds::Qos::latched(), kKept);
      dds::History<tiago_msgs::msg::GripperState> gripper(node, "gripper/state", dds::Qos::reliable(5), kGripperKept);
      bt::Checkpoint checkpointed;  // as last written
      std::unique_ptr<dds::NavigateClient> navigate;
      std::unique_ptr<dds::ManipulateClient> manipulate;
      std::unique_ptr<dds::LockstepParticipant> lockstep;
      lockstep = std::make_unique<dds::LockstepParticipant>(
          node, node.name(),
          [&](Nanos t) {
            if (!ready) return;
            std::lock_guard lock(mutex);
            if (outcome) return;
            context.now = t;
            bt::Status s;
            try {
              s = to_seconds(t) > limit ? bt::Status::kFailure : tree->tick_once();
              if (to_seconds(t) > limit) log::error("tiago_bt: the tree ran past {} s of simulation time", limit);
            } catch (const std::exception& e) {
              log::error("tiago_bt: {}", e.what());
              s = bt::Status::kFailure;
            }
            if (!checkpoint_file.empty()) {
              if (auto progress = bt::checkpoint_of(context); progress != checkpointed) {
                try {
                  bt::save_checkpoint(checkpoint_file, progress);
                  checkpointed = std::move(progress);
                } catch (const std::exception& e) {
                  log::warn("tiago_bt: {}", e.what());
                }
              }
            }
            if (s == bt::Status::kRunning) return;
            tree->halt();
            outcome = s;
            lockstep->hold();  // time stops here until this participant leaves
            cv.notify_all();
          },
          !free_running, [&] { return ready && navigate->servers() > 0 && manipulate->servers() > 0; });
      navigate = std::make_unique<dds::NavigateClient>(node, "navigate", *lockstep);
      manipulate = std::make_unique<dds::ManipulateClient>(node, "manipulate", *lockstep);
      context.lockstep = lockstep.get();
      context.navigate = navigate.get();
      context.manipulate = manipulate.get();
      context.detections = &detections;
      context.pose = &pose;
      context.map = &map;
      context.cspace = &cspace;
      context.height_map = &height_map;
      context.gripper = &gripper;
      bt::Factory factory;
      bt::register_mission_nodes(factory, context);
      bt::TreeOptions options;
      options.clock = [&] { return to_seconds(context.now); };
      try {
        tree = std::make_unique<bt::Tree>(factory.load_file(tree_file, options));
      } catch (const bt::LoadError& e) {
        log::error("tiago_bt: {}", e.what());
        return 2;
      }
      const auto targets = bt::count_targets(*tree);
      log::info("tiago_bt: running {} ({} targets)", tree_file, targets);
      if (const auto saved = checkpoint_file.empty() ? std::nullopt : bt::load_checkpoint(checkpoint_file)) {
        bt::resume(context, *saved);
        checkpointed = *saved;
        log::info("tiago_bt: resuming from {}: {}", checkpoint_file, bt::describe(*saved));
        // The tree before this one may have died mid-request: what it left
        // running is stopped before this one decides anything (a grasp
        // going on would close the fingers after they were asked whether
        // they hold the jar). Time waits for this participant meanwhile.
        const bool navigate_stopped = navigate->cancel_all(std::chrono::seconds(5));
        const bool stopped = manipulate->cancel_all(std::chrono::seconds(5)) && navigate_stopped;
        if (stopped) log::info("tiago_bt: navigate and manipulate stop what the tree before this one left running");
        else log::warn("tiago_bt: navigate or manipulate did not confirm it stops what the tree before this one left");
      }
      ready = true;
      std::unique_lock lock(mutex);
      while (!outcome && !shutdown::requested()) cv.wait_for(lock, std::chrono::milliseconds(100));
      if (!outcome) {
        tree->halt();
        log::warn("tiago_bt: stopped by a signal");
        last_line = context.targets.summary(targets);
        return 1;
      }
      log::info("tiago_bt: the tree ends with {} at t = {:.1f} s", bt::to_string(*outcome), to_seconds(context.now));
      lockstep->stop();
      last_line = context.targets.summary(targets);
      if (*outcome != bt::Status::kSuccess) return 1;
      if (!context.targets.complete(targets)) {
        // The give-up path lets the tree go on to the next jar and succeed:
        // the mission fell short all the same.
        log::warn("tiago_bt: the tree succeeded without carrying every target");
        return 1;
      }
      return 0;
    }();
    if (!last_line.empty()) log::info("tiago_bt: {}", last_line);
    return code;
  });
}
