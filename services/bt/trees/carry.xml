<?xml version="1.0"?>
<!-- The subtrees the missions share (<include path="carry.xml"/>). They
     hold no coordinates of the room: the robot explores it, looks for each
     jar, and chooses where to stand and where to put the jar down from what
     it has seen and the surfaces of the places file (deploy/places). -->
<root BTCPP_format="4">
  <!-- The room mapped: a saved map (deploy/compose.sh mission TREE --map
       MAP.yaml), or frontier exploration until no reachable frontier is left. -->
  <BehaviorTree ID="KnowTheRoom">
    <Fallback name="a saved map, or explore the room">
      <MapKnown min_known="0.5"/>
      <Sequence name="explore">
        <Explore/>
        <Say message="map made"/>
      </Sequence>
    </Fallback>
  </BehaviorTree>

  <!-- A first pass over the jars: one jar, or put it off until the others
       have been carried (a jar in front of it may be what keeps the arm
       from it), and go on with the next. A jar carried already is one that
       a tree started again (tiago_bt checkpoint) carried before. -->
  <BehaviorTree ID="CarryOrPutOff">
    <Fallback name="carry it or put it off">
      <TargetIsCarried target="{label}"/>
      <SubTree ID="CarryJar" label="{label}"/>
      <Sequence name="put off">
        <ForceSuccess><SubTree ID="EmptyTheHand" label="{label}"/></ForceSuccess>
        <Fallback name="unless it was carried after all">
          <TargetIsCarried target="{label}"/>
          <Sequence name="put off">
            <Say message="put off until the others are carried:" what="{label}"/>
            <ForceSuccess><ArmPose name="tuck" pose="tucked"/></ForceSuccess>
          </Sequence>
        </Fallback>
      </Sequence>
    </Fallback>
  </BehaviorTree>

  <!-- One jar not yet carried, or say why not and go on with the next. -->
  <BehaviorTree ID="CarryOrGiveUp">
    <Fallback name="carry it or give up">
      <TargetIsCarried target="{label}"/>
      <SubTree ID="CarryJar" label="{label}"/>
      <Sequence name="give up">
        <ForceSuccess><SubTree ID="EmptyTheHand" label="{label}"/></ForceSuccess>
        <Fallback name="unless it was carried after all">
          <TargetIsCarried target="{label}"/>
          <SubTree ID="GiveUp" label="{label}"/>
        </Fallback>
      </Sequence>
    </Fallback>
  </BehaviorTree>

  <!-- After a carry failed with this jar in the hand (the back-up blocked,
       say): put it back where it was gripped, or else take it to the table
       after all. Fails while the jar is still held: let go in mid-air, it
       would fall, and the next grasp would open the hand. -->
  <BehaviorTree ID="EmptyTheHand">
    <Fallback name="empty the hand">
      <Inverter><Holding label="{label}"/></Inverter>
      <Sequence name="put it back">
        <GripStand back_in="{back_in}"/>
        <DriveStraight name="back in" distance="{back_in}"/>
        <PutBack/>
        <Say message="put back where it was gripped:" what="{label}"/>
      </Sequence>
      <Sequence name="take it to the table after all">
        <ArmPose name="carry" pose="tucked"/>
        <SubTree ID="PutDown" label="{label}"/>
      </Sequence>
    </Fallback>
  </BehaviorTree>

  <!-- After a jar failed for good: say so, and get ready for the next one.
       TargetGivenUp tells tiago_bt, which then exits non-zero. -->
  <BehaviorTree ID="GiveUp">
    <Sequence name="give up">
      <Say message="gave up on" what="{label}"/>
      <TargetGivenUp target="{label}"/>
      <ForceSuccess><ArmPose name="tuck" pose="tucked"/></ForceSuccess>
    </Sequence>
  </BehaviorTree>

  <!-- One jar from wherever it is to a free spot on the placement surface.
       Each instance's TargetCarried is one of the mission's targets. -->
  <BehaviorTree ID="CarryJar">
    <Sequence name="carry a jar">
      <Inverter name="the hand is free"><Holding/></Inverter>
      <SearchJar label="{label}" jar="{jar}"/>
      <!-- A stand pose in the margin the planner keeps from things is
           reached straight from one outside it, without turning. -->
      <StandPoint name="where to stand for the grasp" target="{jar}" work="grasp" approach="{approach}"
                  closer="{closer}"/>
      <Navigate name="to the jar" goal="{approach}"/>
      <DriveStraight name="in to the jar" distance="{closer}"/>
      <ArmPose name="look" pose="look_at_counter"/>
      <RetryUntilSuccessful num_attempts="2">
        <Sequence name="pick up">
          <Say message="pick up attempted:" what="{label}"/>
          <FindJar label="{label}" jar="{jar}" timeout="3"/>
          <Grasp target="{jar}" label="{label}"/>
          <Say message="gripped" what="{label}"/>
        </Sequence>
      </RetryUntilSuccessful>
      <!-- The grasp is planned for this back-up (manipulation's back_up):
           it lifts the jar clear of what the back-up would drag it through. -->
      <DriveStraight name="back up" distance="-0.2"/>
      <ArmPose name="carry" pose="tucked"/>
      <SubTree ID="PutDown" label="{label}"/>
    </Sequence>
  </BehaviorTree>

  <!-- The jar in the hand, with the arm in its carry pose, to a free spot
       on the placement surface. A spot that turns out not to do (the arm's
       plan from where the robot stopped fails) is not offered again. A
       place that failed on the way (the manipulation service died, say)
       may leave the arm out over the table: it goes back to the carry pose
       before the robot drives again. -->
  <BehaviorTree ID="PutDown">
    <Sequence name="put it down">
      <RetryUntilSuccessful num_attempts="3">
        <Fallback name="put it down, or get ready to try again">
          <Sequence name="put it down">
            <PlaceSpot spot="{spot}" approach="{approach}" closer="{closer}"/>
            <Navigate name="to the table" goal="{approach}"/>
            <DriveStraight name="in to the table" distance="{closer}"/>
            <Place target="{spot}"/>
          </Sequence>
          <ForceFailure><ArmPose name="carry" pose="tucked"/></ForceFailure>
        </Fallback>
      </RetryUntilSuccessful>
      <Say message="released" what="{label}"/>
      <TargetCarried target="{label}"/>
      <ArmPose name="tuck" pose="tucked"/>
      <DriveStraight name="back off" distance="-0.2"/>
    </Sequence>
  </BehaviorTree>
</root>
