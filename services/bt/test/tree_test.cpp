#include "services/bt/tree.hpp"

#include "services/bt/factory.hpp"
#include "services/bt/test/test_nodes.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace tiago::bt {
namespace {

using testing::make_factory;
using testing::Probes;
using testing::xml_tree;

const char* const kMission = R"(<Sequence name="mission">
  <Step name="a"/>
  <Fallback>
    <Check name="ok"/>
    <Step name="b"/>
  </Fallback>
</Sequence>)";

TEST(Tree, TickUntilDoneCallsBetweenTicksAndStopsAtTheLimit) {
  Probes probes;
  probes["a"].script = {Status::kRunning, Status::kRunning, Status::kSuccess};
  probes["ok"].then = Status::kSuccess;
  const Factory factory = make_factory(probes);
  Tree tree = factory.load_text(xml_tree(kMission));
  int waits = 0;
  EXPECT_EQ(tree.tick_until_done(10, [&waits] { ++waits; }), Status::kSuccess);
  EXPECT_EQ(waits, 2);

  probes["a"].script = {};
  probes["a"].then = Status::kRunning;
  EXPECT_EQ(tree.tick_until_done(5), Status::kRunning);
  EXPECT_EQ(probes["a"].ticks, 3 + 5);
  EXPECT_EQ(tree.status(), Status::kRunning);
}

TEST(Tree, VisitListsEveryNodeWithDepthTypeAndStatus) {
  Probes probes;
  probes["a"].then = Status::kSuccess;
  probes["ok"].then = Status::kFailure;
  probes["b"].then = Status::kRunning;
  const Factory factory = make_factory(probes);
  Tree tree = factory.load_text(xml_tree(kMission));
  tree.tick_once();
  std::vector<std::string> lines;
  tree.visit([&lines](const Node& node, int depth) {
    lines.push_back(std::string(2 * static_cast<std::size_t>(depth), ' ') + node.type() + " " + node.name() + " " +
                    std::string(to_string(node.status())));
  });
  EXPECT_EQ(lines, (std::vector<std::string>{"Sequence mission RUNNING", "  Step a SUCCESS", "  Fallback Fallback RUNNING",
                                             "    Check ok FAILURE", "    Step b RUNNING"}));
  EXPECT_EQ(tree.size(), 5u);
}

TEST(Tree, StatusCallbackSeesEveryChange) {
  Probes probes;
  probes["a"].script = {Status::kRunning, Status::kSuccess};
  probes["ok"].then = Status::kSuccess;
  const Factory factory = make_factory(probes);
  Tree tree = factory.load_text(xml_tree(kMission));
  std::vector<std::string> changes;
  tree.set_status_callback([&changes](const Node& node, Status previous, Status current) {
    changes.push_back(node.name() + ":" + std::string(to_string(previous)) + "->" + std::string(to_string(current)));
  });
  Tree moved = std::move(tree);  // the callback survives a move
  EXPECT_EQ(moved.tick_until_done(5), Status::kSuccess);
  EXPECT_EQ(changes, (std::vector<std::string>{
                         "a:IDLE->RUNNING", "mission:IDLE->RUNNING",                     // tick 1
                         "a:RUNNING->SUCCESS", "ok:IDLE->SUCCESS",                        // tick 2
                         "ok:SUCCESS->IDLE", "Fallback:IDLE->SUCCESS",                    // Fallback done
                         "a:SUCCESS->IDLE", "Fallback:SUCCESS->IDLE",                     // Sequence done
                         "mission:RUNNING->SUCCESS"}));
}

TEST(Tree, DestroyingARunningTreeHaltsItsActions) {
  Probes probes;
  probes["a"].then = Status::kRunning;
  const Factory factory = make_factory(probes);
  {
    Tree tree = factory.load_text(xml_tree(kMission));
    EXPECT_EQ(tree.tick_once(), Status::kRunning);
  }
  EXPECT_EQ(probes["a"].halts, 1);
}

TEST(Tree, AThrowingNodeHaltsTheTreeAndPassesTheErrorOn) {
  Probes probes;
  probes["drive"].then = Status::kRunning;
  Factory factory = make_factory(probes);
  factory.register_simple_action("Explode", [](Node&) -> Status { throw std::runtime_error("boom"); });
  Tree tree = factory.load_text(xml_tree(R"(<Parallel><Step name="drive"/><Explode/></Parallel>)"));
  EXPECT_THROW(tree.tick_once(), std::runtime_error);
  EXPECT_EQ(probes["drive"].halts, 1);
}

}  // namespace
}  // namespace tiago::bt
