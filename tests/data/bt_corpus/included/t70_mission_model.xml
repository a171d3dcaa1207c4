<?xml version="1.0" encoding="UTF-8"?>
<!-- Included by t70: a SubTree with its Groot2 model (two ports to remap, one defaulted input,
     one output defaulted to a parent entry). The scripts use && unescaped, as BT.CPP's own
     examples do (tinyxml2 keeps a lone '&'). -->
<root BTCPP_format="4">
  <TreeNodesModel>
    <SubTree ID="Mission">
      <input_port name="tries" default="3"/>
      <input_port name="pilot"/>
      <output_port name="score" default="{final_score}"/>
      <output_port name="phase"/>
    </SubTree>
  </TreeNodesModel>
  <BehaviorTree ID="Mission">
    <Sequence>
      <ScriptCondition code="tries==3 && pilot=='ada'"/>
      <Script code="score:=69; phase:='LANDED'"/>
    </Sequence>
  </BehaviorTree>
</root>
