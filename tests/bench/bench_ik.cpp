// bench_ik: the manipulation service's inverse kinematics (torso lift and
// 7-DOF arm, hold_frame, full pose) on random reachable targets: seeded
// random joint configurations within the limits, their forward kinematics
// the targets, each solved from one fixed seed configuration (a named
// pose). The anchor is TRAC-IK, about 99.5 % solved at under 1 ms.
// Progress on stderr; a summary and FIGURE lines on stdout (DESIGN.md).
#include "common/logging.hpp"
#include "common/main.hpp"
#include "common/robot/kinematics.hpp"
#include "common/robot/robot_description.hpp"
#include "common/shutdown.hpp"
#include "services/manipulation/ik.hpp"
#include "tests/bench/stats.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace tiago;
using Clock = std::chrono::steady_clock;

using stats::percentile;

int bench(int n_targets, std::uint32_t seed, const std::string& seed_pose, bool position_only,
          const manipulation::IkConfig& ik_config) {
  const auto t_begin = Clock::now();
  const robot::Kinematics kinematics(robot::load_robot(robot::default_robot_file()));
  const manipulation::IkSolver solver(kinematics, ik_config);
  const auto& config = solver.config();
  const Eigen::VectorXd start = kinematics.with_pose(seed_pose, kinematics.neutral());
  const auto goal = position_only ? manipulation::IkGoal::kPosition : manipulation::IkGoal::kPose;
  log::info("{} targets for {} ({}), seed {}, each solved from the '{}' pose; tolerance {} m, {} rad", n_targets,
            config.frame, position_only ? "position only" : "full pose", seed, seed_pose,
            config.position_tolerance_m, config.orientation_tolerance_rad);

  std::mt19937 rng(seed);
  std::vector<double> ms, iterations, attempts;
  ms.reserve(static_cast<std::size_t>(n_targets));
  std::map<manipulation::IkError, int> outcomes;
  int solved = 0, limit_violations = 0, wrong_claims = 0;
  double worst_position = 0, worst_orientation = 0;
  for (int i = 0; i < n_targets; ++i) {
    const Eigen::VectorXd q_true = solver.random_configuration(rng, start);
    const Eigen::Isometry3d target = solver.frame_pose(q_true);
    const auto t0 = Clock::now();
    const auto r = solver.solve(target, start, goal);
    ms.push_back(1000 * std::chrono::duration<double>(Clock::now() - t0).count());
    ++outcomes[r.error];
    iterations.push_back(r.iterations);
    attempts.push_back(r.attempts);
    if (!solver.within_limits(r.q)) ++limit_violations;
    if (r.success) {
      ++solved;
      // Check the solver's claim with the forward kinematics, independently.
      const Eigen::Isometry3d reached = solver.frame_pose(r.q);
      const double dp = (reached.translation() - target.translation()).norm();
      const double dr = position_only ? 0.0 : Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle();
      worst_position = std::max(worst_position, dp);
      worst_orientation = std::max(worst_orientation, dr);
      if (dp > config.position_tolerance_m * (1 + 1e-6) || dr > config.orientation_tolerance_rad * (1 + 1e-6))
        ++wrong_claims;
    }
    if ((i + 1) % 2000 == 0)
      log::info("{}/{} targets: {} solved, median {:.3f} ms so far", i + 1, n_targets, solved, percentile(ms, 0.5));
    if (shutdown::requested()) return 1;
  }

  const double rate = static_cast<double>(solved) / n_targets;
  const double median_ms = percentile(ms, 0.5);
  std::printf("%d targets (%s, frame %s, from the '%s' pose, sampler seed %u): %d solved\n", n_targets,
              position_only ? "position only" : "full pose", config.frame.c_str(), seed_pose.c_str(), seed, solved);
  for (const auto& [error, count] : outcomes) std::printf("  %-16s %6d\n", manipulation::to_string(error), count);
  std::printf("time per solve (all, solved or not): median %.3f ms, p95 %.3f ms, p99 %.3f ms, max %.3f ms\n",
              median_ms, percentile(ms, 0.95), percentile(ms, 0.99), *std::max_element(ms.begin(), ms.end()));
  std::printf("iterations per solve: median %.0f, p95 %.0f; attempts: median %.0f, p95 %.0f, max %.0f\n",
              percentile(iterations, 0.5), percentile(iterations, 0.95), percentile(attempts, 0.5),
              percentile(attempts, 0.95), *std::max_element(attempts.begin(), attempts.end()));
  std::printf("solved: worst FK error %.2e m, %.2e rad (tolerance %.0e m, %.0e rad); claims outside it %d; "
              "solutions outside the joint limits %d\n",
              worst_position, worst_orientation, config.position_tolerance_m, config.orientation_tolerance_rad,
              wrong_claims, limit_violations);
  std::printf("FIGURE ik_solve_rate %.4f ratio\n", rate);
  std::printf("  target: at least 0.99 (%s)\n", rate >= 0.99 ? "met" : "missed");
  std::printf("FIGURE ik_median_ms %.4f ms\n", median_ms);
  std::printf("  target: under 1 ms (%s)\n", median_ms < 1.0 ? "met" : "missed");
  std::printf("FIGURE ik_p95_ms %.4f ms\n", percentile(ms, 0.95));
  std::printf("wall time %.1f s\n", std::chrono::duration<double>(Clock::now() - t_begin).count());
  return wrong_claims == 0 && limit_violations == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The manipulation service's IK on random reachable poses: solve rate and time per solve."};
  int targets = 10000;
  std::uint32_t seed = 1;
  std::string seed_pose = "drive";
  bool position_only = false;
  tiago::manipulation::IkConfig ik;  // the service's defaults unless overridden here
  app.add_option("--targets", targets, "random reachable targets")->check(CLI::Range(1, 10000000));
  app.add_option("--seed", seed, "seed of the target sampler");
  app.add_option("--seed-pose", seed_pose, "the named pose every solve starts from");
  app.add_flag("--position-only", position_only, "targets constrain the position only");
  app.add_option("--max-attempts", ik.max_attempts, "IK: the seed plus random restarts")->capture_default_str();
  app.add_option("--max-iterations", ik.max_iterations, "IK: iterations per attempt")->capture_default_str();
  app.add_option("--timeout", ik.timeout_s, "IK: wall-time budget per solve, s (0: none)")->capture_default_str();
  tiago::parse_cli(app, argc, argv);
  return tiago::run_main("bench_ik", [&] { return bench(targets, seed, seed_pose, position_only, ik); });
}
