<?xml version="1.0" encoding="UTF-8"?>
<!-- btrl-expect
ticks: 1
status: SUCCESS
say: go to the dock|slowly
-->
<!-- Groot2's SubTree model: "target" has no default, so each <SubTree> remaps it; "speed" has
     one and is left out. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <SubTree ID="Travel" target="go to the dock"/>
  </BehaviorTree>
  <BehaviorTree ID="Travel">
    <Sequence>
      <SaySomething message="{target}"/>
      <SaySomething message="{speed}"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="Travel" editable="true">
      <input_port name="target"/>
      <input_port name="speed" default="slowly"/>
    </SubTree>
    <Action ID="SaySomething"><input_port name="message" type="std::string"/></Action>
  </TreeNodesModel>
</root>
