<?xml version="1.0" encoding="UTF-8"?>
<!-- Fuzz seed: the extension points: a user ControlNode (TurnTaker) and DecoratorNode (Twice), a
     custom port type (Pose "x,y"), a vector of it, an enum port with scripting enums, Switch by
     enum name. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <TurnTaker>
      <Twice><GoToPose goal="1,2" waypoints="0,0;1.5,-2" mode="FAST" reached="{p}"/></Twice>
      <Sequence>
        <Script code="m := SLOW"/>
        <GoToPose goal="{p}" mode="{m}" _skipIf="m == SLOW"/>
        <Switch2 variable="{m}" case_1="FAST" case_2="SLOW">
          <AlwaysFailure/><SubTree ID="Leg" target="3,4"/><AlwaysSuccess/>
        </Switch2>
      </Sequence>
      <Control ID="TurnTaker"><Decorator ID="Twice"><Sync name="s"/></Decorator></Control>
    </TurnTaker>
  </BehaviorTree>
  <BehaviorTree ID="Leg">
    <GoToPose goal="{target}" mode="2"/>
  </BehaviorTree>
</root>
