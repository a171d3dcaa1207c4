<?xml version="1.0" encoding="UTF-8"?>
<!-- btrl-expect
ticks: 1
status: SUCCESS
say: LANDED
bb: final_score=69
-->
<!-- The SubTree and its model come from an included document; this tree remaps only the ports
     the model leaves without a default. -->
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <include path="included/t70_mission_model.xml"/>
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code=" who:='ada' "/>
      <SubTree ID="Mission" pilot="{who}" phase="{where}"/>
      <ScriptCondition code=" final_score==69 && where=='LANDED' "/>
      <SaySomething message="{where}"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="SaySomething"><input_port name="message" type="std::string"/></Action>
  </TreeNodesModel>
</root>
