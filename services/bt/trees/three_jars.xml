<?xml version="1.0"?>
<!-- The whole mission: know the room, then carry the three jars from the
     worktops to the placement table, one after the other, and place them
     upright apart; a jar that could not be carried is tried once more
     after the others. No coordinates: see carry.xml. -->
<root BTCPP_format="4" main_tree_to_execute="ThreeJars">
  <include path="carry.xml"/>
  <BehaviorTree ID="ThreeJars">
    <Sequence name="mission">
      <SubTree ID="KnowTheRoom"/>
      <ArmPose name="tuck the arm" pose="tucked"/>
      <SubTree ID="CarryOrPutOff" label="honey"/>
      <SubTree ID="CarryOrPutOff" label="jam_purple"/>
      <SubTree ID="CarryOrPutOff" label="jam_red"/>
      <SubTree ID="CarryOrGiveUp" label="honey"/>
      <SubTree ID="CarryOrGiveUp" label="jam_purple"/>
      <SubTree ID="CarryOrGiveUp" label="jam_red"/>
      <Say message="finished"/>
    </Sequence>
  </BehaviorTree>
</root>
