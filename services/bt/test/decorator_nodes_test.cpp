#include "services/bt/decorator_nodes.hpp"

#include "services/bt/test/test_nodes.hpp"

#include <gtest/gtest.h>

namespace tiago::bt {
namespace {

using namespace testing;  // the scripted leaves and the statuses

class DecoratorNodes : public ::testing::Test {
 protected:
  Tree load(const std::string& body) {
    TreeOptions options;
    options.clock = [this] { return now_s_; };
    return factory_.load_text(xml_tree(body), options);
  }
  double now_s_{100.0};
  Probes probes_;
  Factory factory_ = make_factory(probes_);
};

TEST_F(DecoratorNodes, InverterSwapsSuccessAndFailureAndKeepsRunning) {
  probes_["a"].script = {kRunning, kSuccess, kFailure};
  Tree tree = load(R"(<Inverter><Step name="a"/></Inverter>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(tree.tick_once(), kFailure);
  EXPECT_EQ(tree.tick_once(), kSuccess);
}

TEST_F(DecoratorNodes, ForceSuccessAndForceFailureIgnoreTheChildsAnswer) {
  probes_["a"].script = {kFailure, kRunning, kSuccess};
  probes_["b"].script = {kSuccess};
  Tree force_success = load(R"(<ForceSuccess><Step name="a"/></ForceSuccess>)");
  Tree force_failure = load(R"(<ForceFailure><Step name="b"/></ForceFailure>)");
  EXPECT_EQ(force_success.tick_once(), kSuccess);
  EXPECT_EQ(force_success.tick_once(), kRunning);
  EXPECT_EQ(force_success.tick_once(), kSuccess);
  EXPECT_EQ(force_failure.tick_once(), kFailure);
}

TEST_F(DecoratorNodes, RetryUntilSuccessfulRetriesAFailureOnTheNextTick) {
  probes_["grasp"].script = {kFailure, kRunning, kFailure, kSuccess};
  Tree tree = load(R"(<RetryUntilSuccessful num_attempts="3"><Step name="grasp"/></RetryUntilSuccessful>)");
  EXPECT_EQ(tree.tick_until_done(10), kSuccess);
  EXPECT_EQ(probes_["grasp"].ticks, 4);
  EXPECT_EQ(probes_["grasp"].starts, 3);  // three attempts, the second took two ticks
}

TEST_F(DecoratorNodes, RetryUntilSuccessfulFailsAfterTheLastAttempt) {
  probes_["grasp"].then = kFailure;
  Tree tree = load(R"(<RetryUntilSuccessful num_attempts="3"><Step name="grasp"/></RetryUntilSuccessful>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(tree.tick_once(), kFailure);
  EXPECT_EQ(probes_["grasp"].starts, 3);
  // The count starts again for the next run.
  EXPECT_EQ(tree.tick_until_done(10), kFailure);
  EXPECT_EQ(probes_["grasp"].starts, 6);
}

TEST_F(DecoratorNodes, RetryUntilSuccessfulWithMinusOneHasNoLimit) {
  probes_["grasp"].script = std::deque<Status>(50, kFailure);
  Tree tree = load(R"(<RetryUntilSuccessful num_attempts="-1"><Step name="grasp"/></RetryUntilSuccessful>)");
  EXPECT_EQ(tree.tick_until_done(100), kSuccess);
  EXPECT_EQ(probes_["grasp"].starts, 51);
}

TEST_F(DecoratorNodes, TimeoutHaltsTheChildWhenTheInjectedClockRunsOut) {
  probes_["drive"].then = kRunning;
  Tree tree = load(R"(<Timeout msec="500"><Step name="drive"/></Timeout>)");
  // Steps that are exact in binary, so that 0.5 s is reached exactly.
  EXPECT_EQ(tree.tick_once(), kRunning);
  now_s_ += 0.25;
  EXPECT_EQ(tree.tick_once(), kRunning);
  now_s_ += 0.125;
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(probes_["drive"].halts, 0);
  now_s_ += 0.125;
  EXPECT_EQ(tree.tick_once(), kFailure);
  EXPECT_EQ(probes_["drive"].halts, 1);
  EXPECT_EQ(probes_["drive"].ticks, 3);  // not ticked once timed out
  // A new run gets the full time again.
  EXPECT_EQ(tree.tick_once(), kRunning);
  EXPECT_EQ(probes_["drive"].starts, 2);
}

TEST_F(DecoratorNodes, TimeoutPassesOnAnAnswerInTime) {
  probes_["drive"].script = {kRunning, kSuccess};
  Tree tree = load(R"(<Timeout msec="1000"><Step name="drive"/></Timeout>)");
  EXPECT_EQ(tree.tick_until_done(10, [this] { now_s_ += 0.4; }), kSuccess);
  EXPECT_EQ(probes_["drive"].halts, 0);
}

TEST_F(DecoratorNodes, TimeoutWithoutAClockIsALoadError) {
  EXPECT_THROW(factory_.load_text(xml_tree(R"(<Timeout msec="5"><Step name="a"/></Timeout>)")), LoadError);
}

const char* const kSubTreeXml = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <SubTree ID="Pick" jar="{current_jar}" result="{picked}" speed="0.25"/>
  </BehaviorTree>
  <BehaviorTree ID="Pick">
    <Sequence>
      <Copy from="{jar}" to="{result}"/>
      <Copy from="{speed}" to="{speed_seen}"/>
    </Sequence>
  </BehaviorTree>
</root>)";

/// Copy: reads `from` (a string), writes it to `to`.
void register_copy(Factory& factory) {
  factory.register_simple_action(
      "Copy",
      [](Node& node) {
        node.set_output("to", node.get_input<std::string>("from"));
        return kSuccess;
      },
      {input_port<std::string>("from"), output_port<std::string>("to")});
}

TEST_F(DecoratorNodes, SubTreeRemapsPortsToTheParentBothWays) {
  register_copy(factory_);
  TreeOptions options;
  options.blackboard = std::make_shared<Blackboard>();
  options.blackboard->set<std::string>("current_jar", "honey");
  Tree tree = factory_.load_text(kSubTreeXml, options);
  EXPECT_EQ(tree.tick_once(), kSuccess);
  EXPECT_EQ(tree.blackboard().get<std::string>("picked"), "honey");  // written through the remap
  // Keys that are not remapped stay in the subtree.
  EXPECT_FALSE(tree.blackboard().has("speed_seen"));
  EXPECT_FALSE(tree.blackboard().has("speed"));
  const Node& subtree = tree.root();
  EXPECT_EQ(subtree.kind(), NodeKind::kSubTree);
  const Blackboard& inner = subtree.children()[0]->blackboard();
  EXPECT_EQ(inner.get<std::string>("speed_seen"), "0.25");  // a literal
}

TEST_F(DecoratorNodes, SubTreeLiteralsAreConvertedToThePortType) {
  factory_.register_simple_action(
      "Drive",
      [](Node& node) {
        node.set_output("seen", node.get_input<std::vector<double>>("goal"));
        return kSuccess;
      },
      {input_port<std::vector<double>>("goal"), output_port<std::vector<double>>("seen")});
  Tree tree = factory_.load_text(R"(<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main"><SubTree ID="Go" goal="1.5;-2" seen="{seen}"/></BehaviorTree>
    <BehaviorTree ID="Go"><Drive goal="{goal}" seen="{seen}"/></BehaviorTree>
  </root>)");
  EXPECT_EQ(tree.tick_once(), kSuccess);
  EXPECT_EQ(tree.blackboard().get<std::vector<double>>("seen"), (std::vector<double>{1.5, -2}));
}

TEST_F(DecoratorNodes, SubTreeAutoremapSharesEveryKey) {
  register_copy(factory_);
  Tree tree = factory_.load_text(R"(<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main"><SubTree ID="Inner" _autoremap="true"/></BehaviorTree>
    <BehaviorTree ID="Inner"><Copy from="{jar}" to="{copy}"/></BehaviorTree>
  </root>)");
  tree.blackboard().set<std::string>("jar", "jam");
  EXPECT_EQ(tree.tick_once(), kSuccess);
  EXPECT_EQ(tree.blackboard().get<std::string>("copy"), "jam");
}

TEST_F(DecoratorNodes, SubTreeWithoutRemapCannotSeeTheParent) {
  register_copy(factory_);
  Tree tree = factory_.load_text(R"(<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main"><SubTree ID="Inner"/></BehaviorTree>
    <BehaviorTree ID="Inner"><Copy from="{jar}" to="{copy}"/></BehaviorTree>
  </root>)");
  tree.blackboard().set<std::string>("jar", "jam");
  EXPECT_THROW(tree.tick_once(), std::runtime_error);
}

TEST_F(DecoratorNodes, HaltingASubTreeHaltsTheActionInside) {
  probes_["drive"].then = kRunning;
  Tree tree = factory_.load_text(R"(<root BTCPP_format="4" main_tree_to_execute="Main">
    <BehaviorTree ID="Main"><Sequence><SubTree ID="Go"/></Sequence></BehaviorTree>
    <BehaviorTree ID="Go"><Step name="drive"/></BehaviorTree>
  </root>)");
  EXPECT_EQ(tree.tick_once(), kRunning);
  tree.halt();
  EXPECT_EQ(probes_["drive"].halts, 1);
}

}  // namespace
}  // namespace tiago::bt
