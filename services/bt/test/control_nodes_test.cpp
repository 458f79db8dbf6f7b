#include "services/bt/control_nodes.hpp"

#include "services/bt/test/test_nodes.hpp"

#include <gtest/gtest.h>

namespace tiago::bt {
namespace {

using namespace testing;  // the scripted leaves and the statuses

class ControlNodes : public ::testing::Test {
 protected:
  Tree load(const std::string& body) { return factory_.load_text(xml_tree(body)); }
  Probes probes_;
  Factory factory_ = make_factory(probes_);
};

TEST_F(ControlNodes, SequenceResumesAtTheRunningChildWithoutRetickingFinishedOnes) {
  probes_["a"].then = kSuccess;
  probes_["b"].script = {kRunning, kRunning, kSuccess};
  probes_["c"].then = kSuccess;
  Tree tree = load(R"(<Sequence><Step name="a"/><Step name="b"/><Step name="c"/></Sequence>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(probes_["c"].ticks, 0);
  EXPECT_EQ(tree.tick_once(), kSuccess);
  EXPECT_EQ(probes_["a"].ticks, 1);
  EXPECT_EQ(probes_["b"].ticks, 3);
  EXPECT_EQ(probes_["b"].starts, 1);
  EXPECT_EQ(probes_["c"].ticks, 1);
  // Finished: the whole tree is idle again but the root.
  tree.visit([](const Node& node, int depth) {
    if (depth > 0) {
      EXPECT_EQ(node.status(), Status::kIdle) << node.describe();
    }
  });
}

TEST_F(ControlNodes, SequenceFailsAtTheFirstFailureAndThenStartsOver) {
  probes_["a"].then = kSuccess;
  probes_["b"].script = {kFailure, kSuccess};
  Tree tree = load(R"(<Sequence><Step name="a"/><Step name="b"/><Step name="c"/></Sequence>)");
  EXPECT_EQ(tree.tick_once(), kFailure);
  EXPECT_EQ(probes_["c"].ticks, 0);
  EXPECT_EQ(tree.tick_once(), kSuccess);
  EXPECT_EQ(probes_["a"].ticks, 2);  // started over from the first child
  EXPECT_EQ(probes_["c"].ticks, 1);
}

TEST_F(ControlNodes, SequenceWithMemoryResumesAtTheChildThatFailed) {
  probes_["b"].script = {kFailure, kSuccess};
  Tree tree = load(R"(<SequenceWithMemory><Step name="a"/><Step name="b"/></SequenceWithMemory>)");
  EXPECT_EQ(tree.tick_once(), kFailure);
  EXPECT_EQ(tree.tick_once(), kSuccess);
  EXPECT_EQ(probes_["a"].ticks, 1);
  EXPECT_EQ(probes_["b"].ticks, 2);
}

TEST_F(ControlNodes, ReactiveSequenceRechecksConditionsAndHaltsTheRunningChildWhenOneFails) {
  probes_["door open"].script = {kSuccess, kSuccess, kFailure};
  probes_["drive"].then = kRunning;
  Tree tree = load(R"(<ReactiveSequence><Check name="door open"/><Step name="drive"/></ReactiveSequence>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(probes_["door open"].ticks, 2);  // re-ticked while drive runs
  EXPECT_EQ(probes_["drive"].starts, 1);
  EXPECT_EQ(probes_["drive"].halts, 0);
  EXPECT_EQ(tree.tick_once(), kFailure);
  EXPECT_EQ(probes_["drive"].halts, 1);
  EXPECT_EQ(probes_["drive"].ticks, 2);  // not ticked on the failing tick
  EXPECT_EQ(tree.root().children()[1]->status(), Status::kIdle);
}

TEST_F(ControlNodes, ReactiveSequenceHaltsALaterRunningChildWhenAnEarlierOneRuns) {
  probes_["first"].script = {kSuccess, kRunning};
  probes_["second"].then = kRunning;
  Tree tree = load(R"(<ReactiveSequence><Step name="first"/><Step name="second"/></ReactiveSequence>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(probes_["second"].starts, 1);
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(probes_["second"].halts, 1);
}

TEST_F(ControlNodes, FallbackTriesAlternativesInOrderWithMemory) {
  probes_["a"].then = kFailure;
  probes_["b"].script = {kRunning, kSuccess};
  Tree tree = load(R"(<Fallback><Step name="a"/><Step name="b"/><Step name="c"/></Fallback>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(tree.tick_once(), kSuccess);
  EXPECT_EQ(probes_["a"].ticks, 1);
  EXPECT_EQ(probes_["c"].ticks, 0);
}

TEST_F(ControlNodes, FallbackFailsWhenEveryChildFails) {
  probes_["a"].then = kFailure;
  probes_["b"].then = kFailure;
  Tree tree = load(R"(<Fallback><Step name="a"/><Step name="b"/></Fallback>)");
  EXPECT_EQ(tree.tick_once(), kFailure);
  EXPECT_EQ(probes_["a"].ticks, 1);
  EXPECT_EQ(probes_["b"].ticks, 1);
}

TEST_F(ControlNodes, ReactiveFallbackHaltsTheRunningChildWhenAnEarlierOneSucceeds) {
  probes_["at goal"].script = {kFailure, kSuccess};
  probes_["drive"].then = kRunning;
  Tree tree = load(R"(<ReactiveFallback><Check name="at goal"/><Step name="drive"/></ReactiveFallback>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(tree.tick_once(), kSuccess);
  EXPECT_EQ(probes_["drive"].halts, 1);
}

TEST_F(ControlNodes, ParallelSucceedsAtTheSuccessCountAndHaltsTheRest) {
  probes_["a"].script = {kRunning, kSuccess};
  probes_["b"].script = {kSuccess};
  probes_["c"].then = kRunning;
  Tree tree = load(R"(<Parallel success_count="2">
      <Step name="a"/><Step name="b"/><Step name="c"/></Parallel>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(tree.tick_once(), kSuccess);
  EXPECT_EQ(probes_["b"].ticks, 1);  // finished children are not ticked again
  EXPECT_EQ(probes_["c"].halts, 1);
}

TEST_F(ControlNodes, ParallelByDefaultNeedsAllToSucceedAndFailsAtTheFirstFailure) {
  probes_["a"].then = kSuccess;
  probes_["b"].script = {kRunning, kRunning, kSuccess};
  Tree all = load(R"(<Parallel><Step name="a"/><Step name="b"/></Parallel>)");
  EXPECT_EQ(all.tick_until_done(10), kSuccess);
  EXPECT_EQ(probes_["b"].ticks, 3);
  EXPECT_EQ(probes_["a"].ticks, 1);

  probes_["x"].then = kRunning;
  probes_["y"].script = {kRunning, kFailure};
  Tree one_fails = load(R"(<Parallel><Step name="x"/><Step name="y"/></Parallel>)");
  EXPECT_EQ(one_fails.tick_once(), kRunning);
  EXPECT_EQ(one_fails.tick_once(), kFailure);
  EXPECT_EQ(probes_["x"].halts, 1);
}

TEST_F(ControlNodes, ParallelFailsAtTheFailureCountOrWhenSuccessIsOutOfReach) {
  probes_["a"].then = kFailure;
  probes_["b"].then = kRunning;
  probes_["c"].then = kRunning;
  Tree two_failures = load(R"(<Parallel success_count="1" failure_count="2">
      <Step name="a"/><Step name="b"/><Step name="c"/></Parallel>)");
  EXPECT_EQ(two_failures.tick_once(), kRunning);  // one failure of two allowed

  probes_["p"].then = kFailure;
  probes_["q"].then = kRunning;
  probes_["r"].then = kRunning;
  Tree out_of_reach = load(R"(<Parallel success_count="3" failure_count="3">
      <Step name="p"/><Step name="q"/><Step name="r"/></Parallel>)");
  EXPECT_EQ(out_of_reach.tick_once(), kFailure);
  EXPECT_EQ(probes_["q"].ticks, 0);  // decided before the others started
}

TEST_F(ControlNodes, ParallelRejectsACountAboveItsChildren) {
  Tree tree = load(R"(<Parallel success_count="3"><Step name="a"/><Step name="b"/></Parallel>)");
  EXPECT_THROW(tree.tick_once(), std::runtime_error);
}

TEST_F(ControlNodes, HaltingASequenceHaltsItsRunningActionOnce) {
  probes_["b"].then = kRunning;
  Tree tree = load(R"(<Sequence><Step name="a"/><Sequence><Step name="b"/></Sequence></Sequence>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  tree.halt();
  tree.halt();
  EXPECT_EQ(probes_["b"].halts, 1);
  tree.visit([](const Node& node, int) { EXPECT_EQ(node.status(), Status::kIdle) << node.describe(); });
  // After a halt it starts from the beginning, and the action afresh.
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(probes_["a"].ticks, 2);
  EXPECT_EQ(probes_["b"].starts, 2);
}

TEST(ControlNodesInCode, SequenceBuiltWithoutXml) {
  Probes probes;
  probes["a"].script = {kRunning, kSuccess};
  Sequence sequence(testing::named("seq"));
  sequence.add_child(std::make_unique<testing::ScriptedAction>(testing::named("a"), probes));
  sequence.add_child(std::make_unique<testing::ScriptedAction>(testing::named("b"), probes));
  EXPECT_EQ(sequence.tick(), kRunning);
  EXPECT_EQ(sequence.tick(), kSuccess);
  EXPECT_EQ(probes["b"].ticks, 1);
}

}  // namespace
}  // namespace tiago::bt
