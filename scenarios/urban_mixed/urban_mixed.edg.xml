<edges>
  <edge id="north" from="street_s" to="street_n" numLanes="1" width="3.2" speed="14"/>
  <edge id="south" from="street_n" to="street_s" numLanes="1" width="3.2" speed="14"/>
  <edge id="sidewalk" from="sidewalk_n" to="sidewalk_s" numLanes="1" width="2" speed="5" allow="pedestrian" spreadType="center"/>
  <edge id="crossing" from="crossing_w" to="crossing_e" numLanes="1" width="2" speed="5" allow="pedestrian" spreadType="center"/>
</edges>
