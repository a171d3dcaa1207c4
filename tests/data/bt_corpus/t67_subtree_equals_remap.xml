<?xml version="1.0" encoding="UTF-8"?>
<!-- btrl-expect
ticks: 1
status: SUCCESS
say: from the top|a constant|from the top
-->
<!-- "{=}" remaps a SubTree port to the parent entry of the same name; a literal remap sets the
     SubTree's own entry and leaves the parent's untouched. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code=" line:='from the top' "/>
      <SubTree ID="Speak" line="{=}"/>
      <SubTree ID="Speak" line="a constant"/>
      <SaySomething message="{line}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Speak">
    <SaySomething message="{line}"/>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="SaySomething"><input_port name="message" type="std::string"/></Action>
    <Action ID="ThinkWhatToSay"><output_port name="text" type="std::string"/></Action>
  </TreeNodesModel>
</root>
