<?xml version="1.0" encoding="UTF-8"?>
<!-- obstacle2d-forbidden (SPEC.md section 2.1): K = 3 learned MoveRelative moves, then MoveTo(G); fails on a collision or on entering the forbidden region above the obstacle. -->
<!-- learn(lo, hi) marks a learnable parameter in [lo, hi] (btrl); it is a plain attribute value. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <ReactiveSequence>
      <NotColliding/>
      <NotInForbiddenRegion/>
      <Sequence>
        <MoveRelative dx="learn(-0.5, 0.5)" dz="learn(-0.5, 0.5)"/>
        <MoveRelative dx="learn(-0.5, 0.5)" dz="learn(-0.5, 0.5)"/>
        <MoveRelative dx="learn(-0.5, 0.5)" dz="learn(-0.5, 0.5)"/>
        <MoveTo goal="1.0;0.05"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="MoveRelative">
      <input_port name="dx" type="double">relative x motion [m]; learned</input_port>
      <input_port name="dz" type="double">relative z motion [m]; learned</input_port>
    </Action>
    <Action ID="MoveTo">
      <input_port name="goal" type="std::vector&lt;double&gt;">target x;z [m]</input_port>
    </Action>
    <Condition ID="NotColliding"/>
    <Condition ID="NotInForbiddenRegion"/>
  </TreeNodesModel>
</root>
