<?xml version="1.0" encoding="UTF-8"?>
<!-- pivoting (SPEC.md section 2.4): AN1 advances along x until the contact force exceeds the
     threshold (its x at contact is the context); AN2 and AN3 learn (dx, dz); AN4 learns dz towards
     the fixed x goal x_4 = 0.34. Fails as soon as the box drops. The bounds keep the search near
     motions that can stand a box up. They were set from where uniform random thetas succeed on
     the pi_i training boxes (the landscape of pivoting_bench, docs/pivoting.md): 13% of episodes
     succeed in them, against 5% in the bounds before (with which BT-SAC did not learn) and none
     of 120 in [-0.1, 0.1] x [0, 0.2]. -->
<!-- Learnable ports read blackboard entries {theta_<i>_<port>} that the upper-level policy writes
     when action i starts; TreeNodesModel declares each entry learn(lo, hi) (its bounds) in the
     MainTree model, which BehaviorTree.CPP reads as a port description. btrl also reads the
     shorthand dx="learn(lo, hi)" written on the port itself. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <ReactiveSequence>
      <BoxNotDropped/>
      <Sequence>
        <ReactiveFallback>
          <ContactForceAbove threshold="3.0"/>
          <MoveAlongX dx="0.30"/>
        </ReactiveFallback>
        <MoveRelative dx="{theta_1_dx}" dz="{theta_1_dz}"/>
        <MoveRelative dx="{theta_2_dx}" dz="{theta_2_dz}"/>
        <MoveToX x="0.34" dz="{theta_3_dz}"/>
      </Sequence>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="MainTree">
      <input_port name="theta_1_dx" type="double">learn(0.01, 0.05)</input_port>
      <input_port name="theta_1_dz" type="double">learn(0.06, 0.16)</input_port>
      <input_port name="theta_2_dx" type="double">learn(0.08, 0.18)</input_port>
      <input_port name="theta_2_dz" type="double">learn(0.00, 0.10)</input_port>
      <input_port name="theta_3_dz" type="double">learn(-0.02, 0.05)</input_port>
    </SubTree>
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
