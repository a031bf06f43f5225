<!-- A 300-degree arc of radius 30 m around the origin, driven counter-clockwise (a left turn). -->
<nodes>
  <node id="start" x="0.0000" y="-30.0000" type="priority"/>
  <node id="end" x="-25.9808" y="-15.0000" type="priority"/>
</nodes>
