<!-- A 300-degree arc of radius 35 m around the origin, driven counter-clockwise (a left turn). -->
<nodes>
  <node id="start" x="0.000000" y="-35.000000" type="priority"/>
  <node id="end" x="-30.310889" y="-17.500000" type="priority"/>
</nodes>
