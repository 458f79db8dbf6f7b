#include "services/bt/factory.hpp"

#include "services/bt/test/test_nodes.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace tiago::bt {
namespace {

using testing::make_factory;
using testing::Probes;

class FactoryXml : public ::testing::Test {
 protected:
  /// Loading `xml` throws a LoadError at `line` whose message contains `what`.
  void expect_error(const std::string& xml, int line, const std::string& what) {
    try {
      factory_.load_text(xml, {}, "mission.xml");
      ADD_FAILURE() << "no error; expected line " << line << ": " << what;
    } catch (const LoadError& e) {
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.source(), "mission.xml");
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("mission.xml:" + std::to_string(line) + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(what), std::string::npos) << message;
    }
  }
  Probes probes_;
  Factory factory_ = make_factory(probes_);
};

TEST_F(FactoryXml, MalformedXmlNamesTheLine) {
  expect_error(R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <Step name="a">
    </Sequence>
  </BehaviorTree>
</root>)",
               4, "malformed XML: XML_ERROR_MISMATCHED_ELEMENT");
}

TEST_F(FactoryXml, UnknownNodeTypeNamesTheLine) {
  expect_error(R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <Step name="a"/>
      <MoveToo goal="{waypoint}"/>
    </Sequence>
  </BehaviorTree>
</root>)",
               5, "unknown node type 'MoveToo'");
}

TEST_F(FactoryXml, MissingRequiredPortNamesTheLine) {
  expect_error(R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <RetryUntilSuccessful>
      <Step name="a"/>
    </RetryUntilSuccessful>
  </BehaviorTree>
</root>)",
               3, "needs port 'num_attempts'");
}

TEST_F(FactoryXml, UnknownPortNamesTheLineAndTheKnownPorts) {
  expect_error(R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Parallel success_count="1"
              failure_cont="1">
      <Step name="a"/>
    </Parallel>
  </BehaviorTree>
</root>)",
               3, "'Parallel' has no port 'failure_cont' (its ports: success_count, failure_count)");
  expect_error(testing::xml_tree(R"(<Step name="a" speed="2"/>)"), 3, "'Step' has no port 'speed' (it has no ports)");
}

TEST_F(FactoryXml, LiteralOfTheWrongTypeNamesTheLine) {
  expect_error(testing::xml_tree(R"(<RetryUntilSuccessful num_attempts="three"><Step/></RetryUntilSuccessful>)"), 3,
               "port 'num_attempts' of 'RetryUntilSuccessful': expected an integer, got 'three'");
}

TEST_F(FactoryXml, UnsupportedAttributeIsAnError) {
  expect_error(testing::xml_tree(R"(<Step name="a" _skipIf="done"/>)"), 3, "'_skipIf' is not supported");
}

TEST_F(FactoryXml, OutputPortNeedsAKey) {
  factory_.register_simple_action("Detect", [](Node&) { return Status::kSuccess; },
                                  {output_port<std::string>("jar")});
  expect_error(testing::xml_tree(R"(<Detect jar="honey"/>)"), 3, "needs a blackboard {key}");
}

TEST_F(FactoryXml, UnknownSubTreeNamesTheLineAndTheTrees) {
  expect_error(R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <SubTree ID="Pick"/>
      <SubTree ID="Plcae"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Pick"><Step/></BehaviorTree>
</root>)",
               5, "unknown SubTree ID 'Plcae' (trees in the file: Main, Pick)");
}

TEST_F(FactoryXml, RecursiveSubTreeIsAnError) {
  expect_error(R"(<root BTCPP_format="4" main_tree_to_execute="A">
  <BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree>
  <BehaviorTree ID="B">
    <SubTree ID="A"/>
  </BehaviorTree>
</root>)",
               4, "SubTree 'A' contains itself (A, B, A)");
}

TEST_F(FactoryXml, SeveralTreesNeedMainTreeToExecute) {
  expect_error(R"(<?xml version="1.0"?>
<root BTCPP_format="4">
  <BehaviorTree ID="A"><Step/></BehaviorTree>
  <BehaviorTree ID="B"><Step/></BehaviorTree>
</root>)",
               2, "several trees (A, B) and <root> has no main_tree_to_execute");
  expect_error(R"(<root BTCPP_format="4" main_tree_to_execute="C">
  <BehaviorTree ID="A"><Step/></BehaviorTree>
</root>)",
               1, "the main tree 'C' is not in the file (trees: A)");
}

TEST_F(FactoryXml, FormatOtherThanFourIsAnError) {
  expect_error(R"(<root BTCPP_format="3"><BehaviorTree ID="A"><Step/></BehaviorTree></root>)", 1,
               "BTCPP_format=\"3\" is not supported");
  expect_error(R"(<root><BehaviorTree ID="A"><Step/></BehaviorTree></root>)", 1, "no BTCPP_format");
  expect_error(R"(<BehaviorTree ID="A"><Step/></BehaviorTree>)", 1, "expected <root BTCPP_format=\"4\">");
}

TEST_F(FactoryXml, ChildCountsAreChecked) {
  expect_error(testing::xml_tree("<Inverter>\n<Step/>\n<Step/>\n</Inverter>"), 3,
               "'Inverter' is a decorator and needs exactly one child, not 2");
  expect_error(testing::xml_tree("<Sequence/>"), 3, "'Sequence' is a control node and needs at least one child");
  expect_error(testing::xml_tree("<Step>\n<Step/>\n</Step>"), 4, "'Step' is a leaf (Action) and takes no children");
  expect_error("<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"A\">\n<Step/>\n<Step/>\n</BehaviorTree>\n</root>", 4,
               "has more than one root node");
  expect_error("<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"A\"/>\n</root>", 2, "is empty");
}

TEST_F(FactoryXml, DuplicateTreeIdIsAnError) {
  expect_error(R"(<root BTCPP_format="4" main_tree_to_execute="A">
  <BehaviorTree ID="A"><Step/></BehaviorTree>
  <BehaviorTree ID="A"><Step/></BehaviorTree>
</root>)",
               3, "a second <BehaviorTree ID=\"A\"> (the first is at mission.xml:2)");
}

TEST_F(FactoryXml, LoadsTheMainTreeAndIgnoresTheNodesModel) {
  const std::string xml = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Other"><AlwaysFailure/></BehaviorTree>
  <BehaviorTree ID="Main">
    <Sequence name="mission">
      <Action ID="Step" name="explicit"/>
      <Condition ID="Check" name="ok"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Step"><input_port name="whatever"/></Action>
  </TreeNodesModel>
</root>)";
  Tree tree = factory_.load_text(xml);
  EXPECT_EQ(tree.root().name(), "mission");
  EXPECT_EQ(tree.root().type(), "Sequence");
  EXPECT_EQ(tree.root().line(), 4);
  ASSERT_EQ(tree.root().children().size(), 2u);
  EXPECT_EQ(tree.root().children()[0]->type(), "Step");
  EXPECT_EQ(tree.root().children()[0]->name(), "explicit");
  EXPECT_EQ(tree.root().children()[1]->kind(), NodeKind::kCondition);
  EXPECT_EQ(tree.tick_once(), Status::kSuccess);
  EXPECT_EQ(probes_["explicit"].ticks, 1);

  TreeOptions other;
  other.tree_id = "Other";
  EXPECT_EQ(factory_.load_text(xml, other).tick_once(), Status::kFailure);
}

TEST_F(FactoryXml, LiteralsDefaultsAndKeysReachThePorts) {
  struct Seen {
    double speed{0};
    int tries{0};
    bool careful{false};
    std::vector<double> goal;
  } seen;
  factory_.register_simple_action(
      "Configure",
      [&seen](Node& node) {
        seen.speed = node.get_input<double>("speed");
        seen.tries = node.get_input<int>("tries");
        seen.careful = node.get_input<bool>("careful");
        seen.goal = node.get_input<std::vector<double>>("goal");
        return Status::kSuccess;
      },
      {input_port<double>("speed"), input_port<int>("tries", 4, "with a default"), input_port<bool>("careful"),
       input_port<std::vector<double>>("goal")});
  Tree tree = factory_.load_text(testing::xml_tree(R"(<Configure speed="0.5" careful="true" goal="{waypoint}"/>)"));
  tree.blackboard().set("waypoint", std::vector<double>{1.0, 2.0});
  EXPECT_EQ(tree.tick_once(), Status::kSuccess);
  EXPECT_EQ(seen.speed, 0.5);
  EXPECT_EQ(seen.tries, 4);
  EXPECT_TRUE(seen.careful);
  EXPECT_EQ(seen.goal, (std::vector<double>{1.0, 2.0}));
}

TEST_F(FactoryXml, KeyShorthandUsesThePortName) {
  factory_.register_simple_action(
      "Count", [](Node& node) { return node.set_output("count", 3) ? Status::kSuccess : Status::kFailure; },
      {output_port<int>("count")});
  Tree with_key = factory_.load_text(testing::xml_tree(R"(<Count count="{=}"/>)"));
  EXPECT_EQ(with_key.tick_once(), Status::kSuccess);
  EXPECT_EQ(with_key.blackboard().get<int>("count"), 3);
  // An output left out is not written.
  Tree without = factory_.load_text(testing::xml_tree(R"(<Count/>)"));
  EXPECT_EQ(without.tick_once(), Status::kFailure);
  EXPECT_FALSE(without.blackboard().has("count"));
}

TEST_F(FactoryXml, LoadFileNamesTheFileInErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "tiago_bt_factory_test";
  std::filesystem::create_directories(dir);
  const auto good = dir / "good.xml";
  const auto bad = dir / "bad.xml";
  std::ofstream(good) << testing::xml_tree("<AlwaysSuccess/>");
  std::ofstream(bad) << testing::xml_tree("<Nope/>");
  EXPECT_EQ(factory_.load_file(good).tick_once(), Status::kSuccess);
  try {
    factory_.load_file(bad);
    ADD_FAILURE() << "no error";
  } catch (const LoadError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(bad.string() + ":3: unknown node type 'Nope'", 0), 0u) << e.what();
  }
  EXPECT_THROW(factory_.load_file(dir / "missing.xml"), LoadError);
  std::filesystem::remove_all(dir);
}

TEST_F(FactoryXml, IncludedFilesShareTheirTreesAndNameThemselvesInErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "tiago_bt_include_test";
  std::filesystem::create_directories(dir / "parts");
  std::ofstream(dir / "parts" / "common.xml") << R"(<root BTCPP_format="4">
  <BehaviorTree ID="Shared"><Step name="shared step"/></BehaviorTree>
</root>)";
  std::ofstream(dir / "parts" / "broken.xml") << R"(<root BTCPP_format="4">
  <BehaviorTree ID="Broken">
    <Nope/>
  </BehaviorTree>
</root>)";
  std::ofstream(dir / "main.xml") << R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <include path="parts/common.xml"/>
  <BehaviorTree ID="Main"><SubTree ID="Shared"/></BehaviorTree>
</root>)";
  std::ofstream(dir / "uses_broken.xml") << R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <include path="parts/broken.xml"/>
  <BehaviorTree ID="Main"><SubTree ID="Broken"/></BehaviorTree>
</root>)";
  std::ofstream(dir / "twice.xml") << R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <include path="parts/common.xml"/>
  <include path="./parts/common.xml"/>
  <BehaviorTree ID="Main"><SubTree ID="Shared"/></BehaviorTree>
</root>)";
  std::ofstream(dir / "missing.xml") << R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <include path="parts/none.xml"/>
  <BehaviorTree ID="Main"><AlwaysSuccess/></BehaviorTree>
</root>)";

  EXPECT_EQ(factory_.load_file(dir / "main.xml").tick_once(), Status::kSuccess);
  EXPECT_EQ(probes_["shared step"].ticks, 1);
  auto error_of = [&](const std::filesystem::path& file) {
    try {
      factory_.load_file(file);
    } catch (const LoadError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string broken = (dir / "parts" / "broken.xml").string();
  EXPECT_EQ(error_of(dir / "uses_broken.xml").rfind(broken + ":3: unknown node type 'Nope'", 0), 0u)
      << error_of(dir / "uses_broken.xml");
  EXPECT_NE(error_of(dir / "twice.xml").find("included twice"), std::string::npos) << error_of(dir / "twice.xml");
  EXPECT_NE(error_of(dir / "missing.xml").find("cannot read the included file"), std::string::npos)
      << error_of(dir / "missing.xml");
  std::filesystem::remove_all(dir);
}

TEST(Factory, LoadsTheReadmeExample) {
  Factory factory;
  factory.register_simple_action("MoveTo", [](Node&) { return Status::kSuccess; },
                                 {input_port<std::vector<double>>("goal"), input_port<double>("speed", 0.3, "m/s")});
  factory.register_simple_condition("JarSeen", [](Node& node) { return node.blackboard().has("jar"); });
  factory.register_simple_action(
      "Grasp",
      [](Node& node) {
        node.set_output("result", node.get_input<std::string>("target"));
        return Status::kSuccess;
      },
      {input_port<std::string>("target"), output_port<std::string>("result")});
  TreeOptions options;
  options.clock = [] { return 0.0; };
  Tree tree = factory.load_text(R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="mission">
      <MoveTo goal="2.0;1.5"/>
      <Timeout msec="20000">
        <RetryUntilSuccessful num_attempts="3">
          <SubTree ID="Pick" jar="{current_jar}" picked="{holding}"/>
        </RetryUntilSuccessful>
      </Timeout>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Pick">
    <ReactiveSequence>
      <JarSeen/>
      <Action ID="Grasp" target="{jar}" result="{picked}"/>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel><Action ID="Grasp"/></TreeNodesModel>
</root>)",
                                options);
  tree.blackboard().set<std::string>("current_jar", "honey");
  EXPECT_EQ(tree.tick_once(), Status::kSuccess);
  EXPECT_EQ(tree.blackboard().get<std::string>("holding"), "honey");
  EXPECT_EQ(tree.size(), 8u);
}

TEST(Factory, RegistrationRejectsTakenAndReservedIds) {
  Factory factory;
  EXPECT_TRUE(factory.has("Sequence"));
  EXPECT_THROW(factory.register_simple_action("Sequence", [](Node&) { return Status::kSuccess; }),
               std::invalid_argument);
  EXPECT_THROW(factory.register_simple_action("SubTree", [](Node&) { return Status::kSuccess; }),
               std::invalid_argument);
  EXPECT_EQ(factory.ports("Parallel").size(), 2u);
  EXPECT_THROW(factory.ports("Nope"), std::out_of_range);
}

TEST(Factory, ErrorsInANodeConstructorBecomeLoadErrors) {
  struct Picky : ActionNode {
    explicit Picky(NodeConfig config) : ActionNode(std::move(config)) { throw std::invalid_argument("no arm"); }
    Status do_tick() override { return Status::kSuccess; }
  };
  Factory factory;
  factory.register_node<Picky>("Picky");
  try {
    factory.load_text(testing::xml_tree("<Picky/>"));
    ADD_FAILURE() << "no error";
  } catch (const LoadError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("cannot make 'Picky': no arm"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tiago::bt
