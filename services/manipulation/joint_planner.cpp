#include "services/manipulation/joint_planner.hpp"

#include <fmt/format.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <chrono>
#include <mutex>
#include <random>

namespace tiago::manipulation {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* to_string(JointPlanError e) {
  switch (e) {
    case JointPlanError::kOk: return "ok";
    case JointPlanError::kStartInCollision: return "the start is in collision";
    case JointPlanError::kGoalInCollision: return "the goal is in collision";
    case JointPlanError::kNoPath: return "no path found";
    case JointPlanError::kInvalid: return "invalid";
  }
  return "?";
}

namespace {

// Determinism: every random number OMPL draws here comes from an RNG given
// a local seed (the sampler's and the planner's), and the neighbour search
// is linear (GNAT draws from an RNG of its own), so the path does not
// depend on OMPL's global seed nor on what else the process planned
// before. RRT-Connect stops at its first solution: the iteration budget only
// decides whether there is one.

class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};

class SeededRRTConnect : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::RRTConnect(si) {
    rng_.setLocalSeed(seed);
    setNearestNeighbors<ompl::NearestNeighborsLinear>();
  }
};

/// The planned joints within a full configuration.
struct Embedding {
  std::vector<Eigen::Index> index;
  Eigen::VectorXd fixed;  ///< the other joints' values
  Eigen::VectorXd full(const ob::State* s) const {
    Eigen::VectorXd q = fixed;
    const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
    for (std::size_t i = 0; i < index.size(); ++i) q[index[i]] = r->values[i];
    return q;
  }
};

class ArmMotionValidator : public ob::MotionValidator {
 public:
  ArmMotionValidator(const ob::SpaceInformationPtr& si, const ArmChecker& checker, const Embedding& e, double step)
      : ob::MotionValidator(si), checker_(checker), e_(e), step_(step) {}
  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    const bool ok = checker_.check_motion(e_.full(a), e_.full(b), step_, false).free;
    if (ok) ++valid_;
    else ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    const auto m = checker_.check_motion(e_.full(a), e_.full(b), step_, false);
    if (m.free) return ++valid_, true;
    ++invalid_;
    // The last free configuration is one step before the first collision.
    const int n = std::max(1, static_cast<int>(std::ceil((e_.full(b) - e_.full(a)).cwiseAbs().maxCoeff() / step_)));
    const double t = std::max(0.0, m.fraction - 1.0 / n);
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(a, b, t, last_valid.first);
    last_valid.second = t;
    return false;
  }

 private:
  const ArmChecker& checker_;
  const Embedding& e_;
  double step_;
};

double travel(const Eigen::VectorXd& start, const std::vector<Eigen::VectorXd>& path) {
  double sum = 0;
  const Eigen::VectorXd* prev = &start;
  for (const auto& q : path) {
    sum += (q - *prev).norm();
    prev = &q;
  }
  return sum;
}

/// Shortens `path` (start first, goal last) with free straight motions.
std::vector<Eigen::VectorXd> shortcut(const ArmChecker& checker, std::vector<Eigen::VectorXd> path,
                                      const JointPlannerConfig& c) {
  auto free = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return checker.check_motion(a, b, c.max_step, false).free;
  };
  // Greedy: from each kept vertex, to the furthest one in a straight line.
  std::vector<Eigen::VectorXd> kept{path.front()};
  for (std::size_t i = 0; i + 1 < path.size();) {
    std::size_t j = path.size() - 1;
    while (j > i + 1 && !free(path[i], path[j])) --j;
    kept.push_back(path[j]);
    i = j;
  }
  path = std::move(kept);
  // Random partial shortcuts: two points on different legs joined directly.
  std::mt19937 rng(c.seed);
  for (int k = 0; k < c.shortcut_attempts && path.size() > 2; ++k) {
    std::uniform_int_distribution<std::size_t> leg(0, path.size() - 2);
    std::uniform_real_distribution<double> u(0, 1);
    std::size_t i = leg(rng), j = leg(rng);
    if (i == j) continue;
    if (i > j) std::swap(i, j);
    const double ti = u(rng), tj = u(rng);
    const Eigen::VectorXd a = path[i] + ti * (path[i + 1] - path[i]);
    const Eigen::VectorXd b = path[j] + tj * (path[j + 1] - path[j]);
    double along = (path[i + 1] - a).norm() + (b - path[j]).norm();
    for (std::size_t m = i + 1; m < j; ++m) along += (path[m + 1] - path[m]).norm();
    if ((b - a).norm() + 1e-9 >= along)
      continue;  // no shorter
    if (!free(a, b)) continue;
    std::vector<Eigen::VectorXd> next(path.begin(), path.begin() + static_cast<long>(i) + 1);
    if (ti > 1e-6) next.push_back(a);
    next.push_back(b);
    next.insert(next.end(), path.begin() + static_cast<long>(j) + 1, path.end());
    path = std::move(next);
  }
  return path;
}

}  // namespace

JointPath plan_joint_path(const ArmChecker& checker, const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                          const JointPlannerConfig& config) {
  static std::once_flag quiet;
  std::call_once(quiet, [] { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); });
  const auto t0 = std::chrono::steady_clock::now();
  JointPath out;
  auto fail = [&](JointPlanError e, std::string message) {
    out.error = e;
    out.message = std::move(message);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  const auto& k = checker.model().kinematics();
  const auto n = static_cast<Eigen::Index>(k.joint_names().size());
  if (start.size() != n || goal.size() != n)
    return fail(JointPlanError::kInvalid, fmt::format("configurations of {} and {} joints, the robot has {}",
                                                      start.size(), goal.size(), n));
  Embedding e;
  e.fixed = goal;
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(config.joints.size()));
  ob::RealVectorBounds bounds(static_cast<unsigned>(config.joints.size()));
  for (std::size_t i = 0; i < config.joints.size(); ++i) {
    const int index = k.joint_index(config.joints[i]);
    if (index < 0) return fail(JointPlanError::kInvalid, fmt::format("no moving joint '{}'", config.joints[i]));
    e.index.push_back(index);
    const auto& j = k.description().joint(config.joints[i]);
    bounds.setLow(static_cast<unsigned>(i), j.lower);
    bounds.setHigh(static_cast<unsigned>(i), j.upper);
  }
  space->setBounds(bounds);
  const std::uint32_t seed = config.seed;
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });

  // The start and the goal as the planner sees them: the planned joints
  // (clamped into their limits), the others at the goal's values.
  auto in_space = [&](const Eigen::VectorXd& q, ob::ScopedState<>& s) {
    for (std::size_t i = 0; i < e.index.size(); ++i)
      s[i] = std::clamp(q[e.index[i]], bounds.low[i], bounds.high[i]);
  };
  ob::ScopedState<> s(space), g(space);
  in_space(start, s);
  in_space(goal, g);
  const Eigen::VectorXd qs = e.full(s.get()), qg = e.full(g.get());
  if (auto hit = checker.check(qs)) return fail(JointPlanError::kStartInCollision, describe(*hit));
  if (auto hit = checker.check(qg)) return fail(JointPlanError::kGoalInCollision, describe(*hit));

  std::vector<Eigen::VectorXd> path{qs};
  if (checker.check_motion(qs, qg, config.max_step, false).free) {
    path.push_back(qg);
  } else {
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([&](const ob::State* st) { return checker.free(e.full(st)); });
    si->setMotionValidator(std::make_shared<ArmMotionValidator>(si, checker, e, config.max_step));
    og::SimpleSetup ss(si);
    ss.setStartAndGoalStates(s, g);
    auto planner = std::make_shared<SeededRRTConnect>(si, seed);
    planner->setRange(config.range);
    ss.setPlanner(planner);
    ss.setup();
    // RRT-Connect asks the condition once an iteration.
    int iterations = 0;
    const auto guard = ob::timedPlannerTerminationCondition(config.time_limit_s);
    const auto status =
        ss.solve(ob::PlannerTerminationCondition([&] { return ++iterations > config.max_iterations || guard(); }));
    if (status != ob::PlannerStatus::EXACT_SOLUTION)
      return fail(JointPlanError::kNoPath,
                  iterations > config.max_iterations
                      ? fmt::format("RRT-Connect found no path in {} iterations", config.max_iterations)
                      : fmt::format("RRT-Connect found no path before the guard's {:.1f} s", config.time_limit_s));
    path.clear();
    for (const auto* st : ss.getSolutionPath().getStates()) path.push_back(e.full(st));
    path = shortcut(checker, std::move(path), config);
  }
  out.waypoints.assign(path.begin() + 1, path.end());
  out.length = travel(start, out.waypoints);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tiago::manipulation
