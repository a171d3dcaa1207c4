<?xml version="1.0" encoding="UTF-8"?>
<!-- btrl-expect
ticks: 3
status: SUCCESS
say: goal reached
bb: move_result=goal reached
-->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code=" move_goal:='1;2;3' " />
      <SubTree ID="MoveRobot" target="{move_goal}" result="{move_result}" />
      <SaySomething message="{move_result}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="MoveRobot">
    <Fallback>
      <Sequence>
        <MoveBase goal="{target}"/>
        <Script code=" result:='goal reached' " />
      </Sequence>
      <ForceFailure>
        <Script code=" result:='error' " />
      </ForceFailure>
    </Fallback>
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
