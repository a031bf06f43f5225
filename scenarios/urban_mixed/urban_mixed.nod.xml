<!-- A two-way street along x = 0 (north-bound lane x 0..3.2, south-bound x -3.2..0), a
     sidewalk along x = 6.5 and a pedestrian crossing path along y = 40. Paths cross the street
     geometrically without a junction; the route file times the traffic so that nobody meets. -->
<nodes>
  <node id="street_s" x="0" y="-60" type="priority"/>
  <node id="street_n" x="0" y="150" type="priority"/>
  <node id="sidewalk_s" x="9.6" y="0" type="priority"/>
  <node id="sidewalk_n" x="9.6" y="80" type="priority"/>
  <node id="crossing_w" x="-9" y="40" type="priority"/>
  <node id="crossing_e" x="10" y="40" type="priority"/>
</nodes>
