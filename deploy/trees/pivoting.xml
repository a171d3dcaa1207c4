<?xml version="1.0" encoding="UTF-8"?>
<!-- pivoting (SPEC.md section 2.4): AN1 advances along x until the contact force exceeds the
     threshold (its x at contact is the context); AN2 and AN3 learn (dx, dz); AN4 learns dz towards
     the fixed x goal. Fails as soon as the box drops. -->
<!-- learn(lo, hi) marks a learnable parameter in [lo, hi] (btrl); it is a plain attribute value. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <ReactiveSequence>
      <BoxNotDropped/>
      <Sequence>
        <ReactiveFallback>
          <ContactForceAbove threshold="3.0"/>
          <MoveAlongX dx="0.30"/>
        </ReactiveFallback>
        <MoveRelative dx="learn(-0.10, 0.10)" dz="learn(0.00, 0.20)"/>
        <MoveRelative dx="learn(-0.10, 0.10)" dz="learn(0.00, 0.20)"/>
        <MoveToX x="0.30" dz="learn(-0.10, 0.10)"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="MoveAlongX">
      <input_port name="dx" type="double">x motion from the start [m]</input_port>
    </Action>
    <Action ID="MoveRelative">
      <input_port name="dx" type="double">relative x motion [m]; learned</input_port>
      <input_port name="dz" type="double">relative z motion [m]; learned</input_port>
    </Action>
    <Action ID="MoveToX">
      <input_port name="x" type="double">x goal [m]</input_port>
      <input_port name="dz" type="double">relative z motion [m]; learned</input_port>
    </Action>
    <Condition ID="BoxNotDropped"/>
    <Condition ID="ContactForceAbove">
      <input_port name="threshold" type="double">contact force [N]</input_port>
    </Condition>
  </TreeNodesModel>
</root>
