<?xml version="1.0"?>
<!-- The seed's base tier: map the kitchen, then carry the honey jar from
     the counter to the kitchen table and place it upright. Positions are world coordinates (m, rad); the
     jars' come from the camera. -->
<root BTCPP_format="4" main_tree_to_execute="OneJar">
  <BehaviorTree ID="OneJar">
    <Sequence name="mission">
      <!-- Mapping is skipped when the mapping service loaded a saved map
           (deploy/compose.sh mission TREE --map MAP.yaml). -->
      <Fallback name="a saved map, or map the kitchen">
        <MapKnown min_known="0.5"/>
        <SubTree ID="MapKitchen"/>
      </Fallback>
      <ArmPose name="tuck the arm" pose="tucked"/>
      <Fallback name="carry honey or give up">
        <SubTree ID="CarryJar" label="honey" spot="-0.35;-1.30;0.74"/>
        <SubTree ID="GiveUp" label="honey"/>
      </Fallback>
      <Say message="finished"/>
    </Sequence>
  </BehaviorTree>

  <!-- The seed's mapping phase: look round, then drive the exploration route. -->
  <BehaviorTree ID="MapKitchen">
    <Sequence name="map the kitchen">
      <Wait seconds="0.5"/>
      <RetryUntilSuccessful num_attempts="3"><Navigate goal="0.65;-1.2"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><Navigate goal="0.45;-2.9"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><Navigate goal="-1.5;-3.3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><Navigate goal="-1.77;-1.45"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><Navigate goal="-1.55;0.45"/></RetryUntilSuccessful>
      <Say message="map made"/>
    </Sequence>
  </BehaviorTree>

  <!-- After a jar failed for good: say so, and get ready for the next one.
       TargetGivenUp tells tiago_bt, which then exits non-zero. -->
  <BehaviorTree ID="GiveUp">
    <Sequence name="give up">
      <Say message="gave up on" what="{label}"/>
      <TargetGivenUp target="{label}"/>
      <Release name="let go of anything held"/>
      <ArmPose name="tuck" pose="tucked"/>
    </Sequence>
  </BehaviorTree>

  <!-- One jar from the counter to `spot` on the table (fails if it cannot).
       The camera saw the counter from the start pose: the jar's track is
       there from the first second on, wherever the robot is now. Each
       instance's TargetCarried is one of the mission's targets. -->
  <BehaviorTree ID="CarryJar">
    <Sequence name="carry a jar">
      <FindJar label="{label}" jar="{jar}" timeout="5"/>
      <!-- Parked on the line from the middle of the room, facing the jar. -->
      <ApproachPose jar="{jar}" from="0.9;0.2" distance="0.6" pose="{park}"/>
      <Navigate name="to the jar" goal="{park}"/>
      <ArmPose name="look" pose="look_at_counter"/>
      <RetryUntilSuccessful num_attempts="2">
        <Sequence name="pick up">
          <Say message="pick up attempted:" what="{label}"/>
          <FindJar label="{label}" jar="{jar}" timeout="3"/>
          <Grasp target="{jar}"/>
          <Say message="gripped" what="{label}"/>
        </Sequence>
      </RetryUntilSuccessful>
      <DriveStraight name="back up" distance="-0.3"/>
      <ArmPose name="carry" pose="tucked"/>
      <Navigate name="to the table" goal="0.42;-1.46;3.1416"/>
      <Place target="{spot}"/>
      <Say message="released" what="{label}"/>
      <ArmPose name="tuck" pose="tucked"/>
      <DriveStraight name="back off" distance="-0.2"/>
      <TargetCarried target="{label}"/>
    </Sequence>
  </BehaviorTree>
</root>
