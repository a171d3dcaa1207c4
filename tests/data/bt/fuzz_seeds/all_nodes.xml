<?xml version="1.0" encoding="UTF-8"?>
<!-- Fuzz seed: every built-in node, the scripted test doubles (Cond, Sync, Act, Move) and
     learnable, literal and blackboard ports. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <ReactiveSequence name="guard">
      <Cond name="ok"/>
      <Inverter><Cond name="bad"/></Inverter>
      <Parallel success_count="-1" failure_count="1">
        <Sequence>
          <Move name="m1" dx="learn(-0.5, 0.5)" dz="learn(-0.5, 0.5)"/>
          <SequenceWithMemory>
            <Sync name="s1"/>
            <Move name="m2" dx="{dx}" dz="0.25"/>
          </SequenceWithMemory>
        </Sequence>
        <Fallback>
          <ForceFailure><Act name="a1"/></ForceFailure>
          <ReactiveFallback>
            <Cond name="c2"/>
            <RetryUntilSuccessful num_attempts="3"><Act name="a2"/></RetryUntilSuccessful>
          </ReactiveFallback>
        </Fallback>
        <Repeat num_cycles="{cycles}">
          <Timeout msec="200"><Delay delay_msec="10"><ForceSuccess><AlwaysFailure/></ForceSuccess></Delay></Timeout>
        </Repeat>
        <KeepRunningUntilFailure><AlwaysSuccess/></KeepRunningUntilFailure>
      </Parallel>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Move">
      <input_port name="dx" type="double"/>
      <input_port name="dz" type="double"/>
    </Action>
  </TreeNodesModel>
</root>
