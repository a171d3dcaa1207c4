<?xml version="1.0" encoding="UTF-8"?>
<!-- btrl-expect
ticks: 1
status: SUCCESS
say: left arm|right arm|left arm|right arm
-->
<!-- Named SubTree instances: each name is used once in a tree; the same inner names recur
     under two different outer instances, which gives distinct paths (BT.CPP refuses only two
     instances with the same path). -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="BothArms" name="first_pass"/>
      <SubTree ID="BothArms" name="second_pass"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="BothArms">
    <Sequence>
      <SubTree ID="Arm" name="left" side="left arm"/>
      <Fallback>
        <SubTree ID="Arm" name="right" side="right arm"/>
      </Fallback>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Arm">
    <SaySomething message="{side}"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="SaySomething"><input_port name="message" type="std::string"/></Action>
    <Action ID="ThinkWhatToSay"><output_port name="text" type="std::string"/></Action>
  </TreeNodesModel>
</root>
