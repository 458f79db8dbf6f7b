// The tally of a mission's targets: what the give-up path records, what
// the tree's end reports.
#include "services/bt/target_tally.hpp"

#include "services/bt/test/test_nodes.hpp"

#include <gtest/gtest.h>

namespace tiago::bt {
namespace {

// The carry both trees below share: a step, then the target recorded.
const std::string kCarry = R"(
  <BehaviorTree ID="Carry">
    <Sequence>
      <Step name="carry"/>
      <TargetCarried target="{label}"/>
    </Sequence>
  </BehaviorTree>
</root>)";

// Two carries, each with a give-up fallback, as the mission trees have them.
const std::string kTwoTargets = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <Fallback>
        <SubTree ID="Carry" label="honey"/>
        <TargetGivenUp target="honey"/>
      </Fallback>
      <Fallback>
        <SubTree ID="Carry" label="jam_red"/>
        <TargetGivenUp target="jam_red"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>)" + kCarry;

TEST(TargetTally, ATreeThatGivesUpATargetSucceedsButTheTallySaysSo) {
  testing::Probes probes;
  probes["carry"].script = {Status::kSuccess, Status::kFailure};
  Factory factory = testing::make_factory(probes);
  TargetTally tally;
  register_target_nodes(factory, tally);
  auto tree = factory.load_text(kTwoTargets);
  EXPECT_EQ(count_targets(tree), 2u) << "one TargetCarried in each instance of the carry";
  EXPECT_EQ(tree.tick_until_done(10), Status::kSuccess);
  EXPECT_EQ(tally.carried(), std::vector<std::string>{"honey"});
  EXPECT_EQ(tally.given_up(), std::vector<std::string>{"jam_red"});
  EXPECT_FALSE(tally.complete(2));
  EXPECT_EQ(tally.summary(2), "carried 1 of 2 targets (gave up: jam_red)");
}

// The mission trees' two passes: a target put off in the first is tried
// again in the second, and one carried in the first is not.
const std::string kTwoPasses = R"(<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <ForceSuccess><SubTree ID="Carry" label="honey"/></ForceSuccess>
      <ForceSuccess><SubTree ID="Carry" label="jam_red"/></ForceSuccess>
      <Fallback>
        <TargetIsCarried target="honey"/>
        <SubTree ID="Carry" label="honey"/>
        <TargetGivenUp target="honey"/>
      </Fallback>
      <Fallback>
        <TargetIsCarried target="jam_red"/>
        <SubTree ID="Carry" label="jam_red"/>
        <TargetGivenUp target="jam_red"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>)" + kCarry;

TEST(TargetTally, ATargetPutOffIsCarriedOnTheSecondPassAndCountedOnce) {
  testing::Probes probes;
  probes["carry"].script = {Status::kFailure, Status::kSuccess, Status::kSuccess};
  Factory factory = testing::make_factory(probes);
  TargetTally tally;
  register_target_nodes(factory, tally);
  auto tree = factory.load_text(kTwoPasses);
  EXPECT_EQ(count_targets(tree), 2u) << "four carries of two targets";
  EXPECT_EQ(tree.tick_until_done(20), Status::kSuccess);
  EXPECT_EQ(tally.carried(), (std::vector<std::string>{"jam_red", "honey"}));
  EXPECT_TRUE(tally.given_up().empty());
  EXPECT_TRUE(tally.complete(2));
  EXPECT_EQ(probes["carry"].ticks, 3) << "jam_red, carried on the first pass, is not carried again";
}

TEST(TargetTally, EveryTargetCarriedIsComplete) {
  TargetTally tally;
  tally.carried("honey");
  tally.carried("jam_red");
  EXPECT_TRUE(tally.complete(2));
  EXPECT_EQ(tally.summary(2), "carried 2 of 2 targets");
}

TEST(TargetTally, TargetsNeverReachedAreCounted) {
  TargetTally tally;
  tally.carried("honey");
  tally.given_up("jam_purple");
  EXPECT_FALSE(tally.complete(4));
  EXPECT_EQ(tally.summary(4), "carried 1 of 4 targets (gave up: jam_purple; not reached: 2)");
  EXPECT_EQ(TargetTally{}.summary(3), "carried 0 of 3 targets (not reached: 3)");
  EXPECT_TRUE(TargetTally{}.complete(0)) << "a tree without targets";
}

}  // namespace
}  // namespace tiago::bt
