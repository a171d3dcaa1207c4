<?xml version="1.0" encoding="UTF-8"?>
<!-- Fuzz seed: nested SubTrees with explicit remapping, {=}, literals, _autoremap and {@root}. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="Approach" target="{goal}" speed="0.2"/>
      <SubTree ID="Retreat" _autoremap="true" name="back"/>
      <SubTree ID="Approach" target="{=}" speed="{speed}"/>
      <Action ID="MoveTo" goal="1.0;0.05"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Approach">
    <ReactiveSequence>
      <Condition ID="NotColliding"/>
      <MoveRelative dx="{speed}" dz="learn(0.0, 0.2)"/>
      <MoveToX x="0.3" dz="{@lift}"/>
    </ReactiveSequence>
  </BehaviorTree>
  <BehaviorTree ID="Retreat">
    <Fallback>
      <ContactForceAbove threshold="{threshold}"/>
      <MoveAlongX dx="-0.1"/>
    </Fallback>
  </BehaviorTree>
</root>
