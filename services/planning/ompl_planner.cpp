#include "services/planning/ompl_planner.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <mutex>
#include <stdexcept>

namespace tiago::planning {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

Eigen::Vector2d point(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1]};
}

/// Motions checked exactly as A*'s line-of-sight test checks them.
class SegmentValidator : public ob::MotionValidator {
 public:
  SegmentValidator(const ob::SpaceInformationPtr& si, const grid::OccupancyGrid& cs, const Traversability& trav)
      : ob::MotionValidator(si), cs_(cs), trav_(trav) {}

  bool checkMotion(const ob::State* a, const ob::State* b) const override {
    return trav_.segment_free(cs_, point(a), point(b));
  }

  bool checkMotion(const ob::State* a, const ob::State* b, std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(a, b)) return true;
    // The last valid point, by bisection along the segment.
    double lo = 0, hi = 1;
    for (int k = 0; k < 16; ++k) {
      const double mid = 0.5 * (lo + hi);
      const Eigen::Vector2d q = point(a) + mid * (point(b) - point(a));
      (trav_.segment_free(cs_, point(a), q) ? lo : hi) = mid;
    }
    if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(a, b, lo, last_valid.first);
    last_valid.second = lo;
    return false;
  }

 private:
  const grid::OccupancyGrid& cs_;
  const Traversability& trav_;
};

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "rrtconnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "rrtstar") return std::make_shared<og::RRTstar>(si);
  if (name == "prmstar") return std::make_shared<og::PRMstar>(si);
  // BIT* with k-nearest neighbours insists on the name "kBITstar" and
  // warns on every construction under any other.
  if (name == "bitstar") return std::make_shared<og::BITstar>(si, "kBITstar");
  throw std::invalid_argument("unknown planner '" + name + "'");
}

}  // namespace

const std::vector<std::string>& ompl_planner_names() {
  static const std::vector<std::string> names{"rrtconnect", "rrtstar", "prmstar", "bitstar"};
  return names;
}

void init_ompl(std::uint32_t seed) {
  // OMPL takes a seed only before its first random number; later calls
  // would only print an error.
  static std::once_flag once;
  std::call_once(once, [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(seed);
  });
}

OmplResult plan_with_ompl(const grid::OccupancyGrid& cs, const Traversability& trav, const std::string& planner,
                          const Eigen::Vector2d& start, const Eigen::Vector2d& goal, double time_limit) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  const Eigen::Vector2d hi = cs.info.max();
  bounds.setLow(0, cs.info.origin.x());
  bounds.setLow(1, cs.info.origin.y());
  bounds.setHigh(0, hi.x());
  bounds.setHigh(1, hi.y());
  space->setBounds(bounds);
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&](const ob::State* s) { return trav.free(cs, point(s)); });
  si->setMotionValidator(std::make_shared<SegmentValidator>(si, cs, trav));
  og::SimpleSetup ss(si);
  ob::ScopedState<> s(space), g(space);
  s[0] = start.x();
  s[1] = start.y();
  g[0] = goal.x();
  g[1] = goal.y();
  ss.setStartAndGoalStates(s, g);
  ss.setPlanner(make_planner(planner, si));
  ss.setup();

  OmplResult result;
  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = ss.solve(time_limit);
  if (status == ob::PlannerStatus::EXACT_SOLUTION) {
    ss.simplifySolution();
    result.solved = true;
    for (const auto* state : ss.getSolutionPath().getStates()) result.path.push_back(point(state));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace tiago::planning
