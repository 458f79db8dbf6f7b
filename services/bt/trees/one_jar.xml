<?xml version="1.0"?>
<!-- The seed's base tier: know the room, then carry the honey jar from the
     worktop to the placement table and place it upright. No coordinates:
     see carry.xml. -->
<root BTCPP_format="4" main_tree_to_execute="OneJar">
  <include path="carry.xml"/>
  <BehaviorTree ID="OneJar">
    <Sequence name="mission">
      <SubTree ID="KnowTheRoom"/>
      <ArmPose name="tuck the arm" pose="tucked"/>
      <SubTree ID="CarryOrGiveUp" label="honey"/>
      <Say message="finished"/>
    </Sequence>
  </BehaviorTree>
</root>
