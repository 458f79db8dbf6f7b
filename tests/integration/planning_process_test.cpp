// tiago_planning in its own process: plan requests through DDS on a
// configuration space that this test publishes, as tiago_mapping would.
#include "common/dds/action.hpp"
#include "common/dds/conversions.hpp"
#include "services/mapping/cspace.hpp"
#include "tests/eval/world_raster.hpp"
#include "tests/support/process.hpp"

#include <gtest/gtest.h>

#include <signal.h>

namespace tiago::dds {
namespace {

using namespace std::chrono_literals;
namespace ErrorCode = tiago_msgs::msg::ErrorCode_Constants;
using test::ChildProcess;

tiago_msgs::msg::PlanGoal goal_to(double x, double y, const std::string& planner = "") {
  tiago_msgs::msg::PlanGoal g;
  g.start().x(0);
  g.start().y(0);
  g.goal().x(x);
  g.goal().y(y);
  g.planner(planner);
  return g;
}

TEST(PlanningProcess, PlansOnThePublishedConfigurationSpaceAndSaysWhyWhenItCannot) {
  const int domain = test::test_domain(40);
  const auto log = test::temp_log("planning");
  ChildProcess planning({TIAGO_PLANNING, "--no-lockstep"}, test::dds_env(domain), log);
  Node node("planning_test", NodeOptions{"shm", domain});
  SteadyClock clock;
  PlanClient client(node, "plan", clock);
  auto paths = node.latest<nav_msgs::msg::Path>("path", Qos::latched());

  auto r = client.call(goal_to(1.05, 0.5), 20s);
  EXPECT_EQ(r.error_code(), ErrorCode::PLAN_NO_MAP) << r.message();

  auto cspace_pub = node.publisher<nav_msgs::msg::OccupancyGrid>("cspace", Qos::latched());
  cspace_pub->publish(to_msg(eval::perfect_cspace(sim::load_world(TIAGO_SOURCE_DIR "/deploy/worlds/kitchen.yaml")), Nanos{0}));
  // The map reaches the planner asynchronously: ask until it has it.
  ASSERT_TRUE(test::eventually([&] {
    r = client.call(goal_to(1.05, 0.5), 10s);
    return r.error_code() != ErrorCode::PLAN_NO_MAP;
  }, 10s));
  ASSERT_EQ(r.error_code(), ErrorCode::OK) << r.message();
  const auto path = from_path(r.path());
  ASSERT_GE(path.size(), 2u);
  EXPECT_EQ(path.front(), Eigen::Vector2d(0, 0));
  EXPECT_EQ(path.back(), Eigen::Vector2d(1.05, 0.5));
  EXPECT_GE(r.length(), std::hypot(1.05, 0.5) - 1e-9);
  ASSERT_TRUE(test::eventually([&] { return paths->get().has_value(); }, 5s)) << "the path is also on rt/path";
  EXPECT_EQ(from_path(*paths->get()).back(), Eigen::Vector2d(1.05, 0.5));

  r = client.call(goal_to(0.2, -2.9, "rrtconnect"), 20s);
  EXPECT_EQ(r.error_code(), ErrorCode::OK) << r.message();
  EXPECT_NE(r.message().find("rrtconnect"), std::string::npos);

  r = client.call(goal_to(1.85, 0.4), 20s);  // on the counter
  EXPECT_EQ(r.error_code(), ErrorCode::PLAN_GOAL_OCCUPIED) << r.message();
  r = client.call(goal_to(1.0, 0.5, "dijkstra"), 20s);
  EXPECT_EQ(r.error_code(), ErrorCode::INVALID_GOAL) << r.message();
  planning.signal(SIGTERM);
  EXPECT_EQ(planning.wait(10s), std::optional<int>(0)) << test::read_file(log);
}

}  // namespace
}  // namespace tiago::dds
