<?xml version="1.0" encoding="UTF-8"?>
<!-- Included by t63_include.xml (not a corpus entry: no btrl-expect). -->
<root BTCPP_format="4">
  <BehaviorTree ID="Included">
    <SaySomething message="from include"/>
  </BehaviorTree>
</root>
