<?xml version="1.0" encoding="UTF-8"?>
<!-- obstacle2d (SPEC.md section 2.1): K = 4 learned MoveRelative moves, then MoveTo(G); fails on a collision. -->
<!-- Learnable ports read blackboard entries {theta_<i>_<port>} that the upper-level policy writes
     when action i starts; TreeNodesModel declares each entry learn(lo, hi) (its bounds) in the
     MainTree model, which BehaviorTree.CPP reads as a port description. btrl also reads the
     shorthand dx="learn(lo, hi)" written on the port itself. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <ReactiveSequence>
      <NotColliding/>
      <Sequence>
        <MoveRelative dx="{theta_1_dx}" dz="{theta_1_dz}"/>
        <MoveRelative dx="{theta_2_dx}" dz="{theta_2_dz}"/>
        <MoveRelative dx="{theta_3_dx}" dz="{theta_3_dz}"/>
        <MoveRelative dx="{theta_4_dx}" dz="{theta_4_dz}"/>
        <MoveTo goal="1.0;0.05"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="MainTree">
      <input_port name="theta_1_dx" type="double">learn(-0.5, 0.5)</input_port>
      <input_port name="theta_1_dz" type="double">learn(-0.5, 0.5)</input_port>
      <input_port name="theta_2_dx" type="double">learn(-0.5, 0.5)</input_port>
      <input_port name="theta_2_dz" type="double">learn(-0.5, 0.5)</input_port>
      <input_port name="theta_3_dx" type="double">learn(-0.5, 0.5)</input_port>
      <input_port name="theta_3_dz" type="double">learn(-0.5, 0.5)</input_port>
      <input_port name="theta_4_dx" type="double">learn(-0.5, 0.5)</input_port>
      <input_port name="theta_4_dz" type="double">learn(-0.5, 0.5)</input_port>
    </SubTree>
    <Action ID="MoveRelative">
      <input_port name="dx" type="double">relative x motion [m]; learned</input_port>
      <input_port name="dz" type="double">relative z motion [m]; learned</input_port>
    </Action>
    <Action ID="MoveTo">
      <input_port name="goal" type="std::vector&lt;double&gt;">target x;z [m]</input_port>
    </Action>
    <Condition ID="NotColliding"/>
  </TreeNodesModel>
</root>
