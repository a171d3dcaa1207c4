<?xml version="1.0" encoding="UTF-8"?>
<!-- btrl-expect
ticks: 1
status: SUCCESS
say: robot|7|The answer is 42|finished
bb: reply=finished
-->
<!-- A SubTree with both an explicit remapping and _autoremap: "who" comes from the parent's
     "name" entry, "count" by its own name, and what the SubTree writes ("reply", "idea") goes back
     to the parent's entries of the same name. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code=" name:='robot'; count:=7 "/>
      <SubTree ID="Report" who="{name}" _autoremap="true"/>
      <SaySomething message="{idea}"/>
      <SaySomething message="{reply}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Report">
    <Sequence>
      <SaySomething message="{who}"/>
      <SaySomething message="{count}"/>
      <ThinkWhatToSay text="{idea}"/>
      <Script code=" reply:='finished' "/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="SaySomething"><input_port name="message" type="std::string"/></Action>
    <Action ID="ThinkWhatToSay"><output_port name="text" type="std::string"/></Action>
  </TreeNodesModel>
</root>
