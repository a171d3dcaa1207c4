<?xml version="1.0" encoding="UTF-8"?>
<!-- btrl-expect
ticks: 1
status: SUCCESS
-->
<root BTCPP_format="4">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code="flags := 5 | 2; masked := flags &amp; 3; x := flags ^ 1"/>
      <ScriptCondition code="flags == 7 &amp;&amp; masked == 3 &amp;&amp; x == 6 &amp;&amp; ~0 == -1"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="SaySomething"><input_port name="message" type="std::string"/></Action>
    <Action ID="ThinkWhatToSay"><output_port name="text" type="std::string"/></Action>
    <Action ID="CalculateGoal"><output_port name="goal" type="std::vector&lt;double&gt;"/></Action>
    <Action ID="PrintTarget"><input_port name="target" type="std::vector&lt;double&gt;"/></Action>
    <Action ID="MoveBase"><input_port name="goal" type="std::vector&lt;double&gt;"/></Action>
    <Action ID="LongAction"><input_port name="ticks" type="int" default="3"/></Action>
    <Action ID="OpenGripper"/><Action ID="ApproachObject"/><Action ID="CloseGripper"/>
    <Condition ID="CheckBattery"/><Condition ID="BatteryOK"/>
    <Condition ID="IsTrue"><input_port name="value" type="bool"/></Condition>
  </TreeNodesModel>
</root>
