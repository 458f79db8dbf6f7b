#include "services/bt/node.hpp"

#include "services/bt/factory.hpp"
#include "services/bt/test/test_nodes.hpp"

#include <gtest/gtest.h>

namespace tiago::bt {
namespace {

using testing::Probes;
using testing::ScriptedAction;

TEST(StatefulAction, StartsOnceRunsThenHaltsOnceOnlyWhileRunning) {
  Probes probes;
  probes["drive"].script = {Status::kRunning, Status::kRunning};
  probes["drive"].then = Status::kRunning;
  ScriptedAction drive(testing::named("drive"), probes);
  EXPECT_EQ(drive.tick(), Status::kRunning);
  EXPECT_EQ(drive.tick(), Status::kRunning);
  EXPECT_EQ(probes["drive"].starts, 1);
  drive.halt();
  drive.halt();  // not running any more: nothing to stop
  EXPECT_EQ(probes["drive"].halts, 1);
  EXPECT_EQ(drive.status(), Status::kIdle);
  EXPECT_EQ(drive.tick(), Status::kRunning);
  EXPECT_EQ(probes["drive"].starts, 2);  // afresh after the halt
}

TEST(StatefulAction, AFinishedActionStartsAfreshAndIsNotHalted) {
  Probes probes;
  probes["grasp"].then = Status::kSuccess;
  ScriptedAction grasp(testing::named("grasp"), probes);
  EXPECT_EQ(grasp.tick(), Status::kSuccess);
  EXPECT_EQ(grasp.tick(), Status::kSuccess);
  EXPECT_EQ(probes["grasp"].starts, 2);
  grasp.halt();
  EXPECT_EQ(probes["grasp"].halts, 0);
}

TEST(Node, AnIdleAnswerIsALogicError) {
  SimpleAction lazy(testing::named("lazy"), [](Node&) { return Status::kIdle; });
  EXPECT_THROW(lazy.tick(), std::logic_error);
}

TEST(Node, PortReadErrorsNameTheNodePortAndKey) {
  Factory factory;
  factory.register_simple_action(
      "MoveTo", [](Node& node) { return node.get_input<double>("speed") > 0 ? Status::kSuccess : Status::kFailure; },
      {input_port<double>("speed")});
  Tree tree = factory.load_text(testing::xml_tree(R"(<MoveTo name="to the table" speed="{speed}"/>)"), {}, "m.xml");
  try {
    tree.tick_once();
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "MoveTo 'to the table' (m.xml:3): input port 'speed' reads blackboard key 'speed', which is not set");
  }
  tree.blackboard().set<std::string>("speed", "fast");
  try {
    tree.tick_once();
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(),
                 "MoveTo 'to the table' (m.xml:3): input port 'speed' reads blackboard key 'speed': expected a "
                 "number, got 'fast'");
  }
  tree.blackboard().erase("speed");
  tree.blackboard().set("speed", 2);
  EXPECT_THROW(tree.tick_once(), std::runtime_error);
  tree.blackboard().erase("speed");
  tree.blackboard().set("speed", 0.5);
  EXPECT_EQ(tree.tick_once(), Status::kSuccess);
}

TEST(Node, PortsAreReadWithTheirDeclaredType) {
  NodeConfig config = testing::named("n");
  config.ports = {input_port<int>("tries", 2, "")};
  SimpleAction node(std::move(config), [](Node&) { return Status::kSuccess; });
  EXPECT_EQ(node.get_input<int>("tries"), 2);
  EXPECT_THROW(node.get_input<double>("tries"), std::logic_error);
  EXPECT_THROW(node.get_input<int>("nope"), std::logic_error);
  EXPECT_THROW(node.set_output("tries", 3), std::logic_error);
}

TEST(Node, TryInputIsEmptyUntilTheKeyIsSet) {
  Factory factory;
  std::optional<std::vector<double>> seen;
  factory.register_simple_action(
      "Wait",
      [&seen](Node& node) {
        seen = node.try_input<std::vector<double>>("goal");
        return seen ? Status::kSuccess : Status::kRunning;
      },
      {input_port<std::vector<double>>("goal")});
  Tree tree = factory.load_text(testing::xml_tree(R"(<Wait goal="{goal}"/>)"));
  EXPECT_EQ(tree.tick_once(), Status::kRunning);
  tree.blackboard().set("goal", std::vector<double>{1, 2});
  EXPECT_EQ(tree.tick_once(), Status::kSuccess);
  EXPECT_EQ(seen, (std::vector<double>{1, 2}));
}

TEST(Node, NowReadsTheTreeClockAndFailsWithout) {
  double t = 12.5;
  Factory factory;
  double seen = 0;
  factory.register_simple_action("Stamp", [&seen](Node& node) {
    seen = node.now();
    return Status::kSuccess;
  });
  TreeOptions options;
  options.clock = [&t] { return t; };
  EXPECT_EQ(factory.load_text(testing::xml_tree("<Stamp/>"), options).tick_once(), Status::kSuccess);
  EXPECT_EQ(seen, 12.5);
  EXPECT_THROW(factory.load_text(testing::xml_tree("<Stamp/>")).tick_once(), std::logic_error);
}

TEST(Node, DescribeNamesTypeNameAndLine) {
  NodeConfig config = testing::named("to the table");
  config.type = "MoveTo";
  config.source = "m.xml";
  config.line = 7;
  SimpleAction node(config, [](Node&) { return Status::kSuccess; });
  EXPECT_EQ(node.describe(), "MoveTo 'to the table' (m.xml:7)");
  EXPECT_EQ(SimpleAction(testing::named("Stop"), [](Node&) { return Status::kSuccess; }).describe(), "Stop");
  EXPECT_EQ(to_string(Status::kRunning), "RUNNING");
  EXPECT_EQ(to_string(NodeKind::kDecorator), "Decorator");
}

}  // namespace
}  // namespace tiago::bt
