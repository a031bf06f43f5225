<edges>
  <edge id="ego_road" from="ego_s" to="ego_n" numLanes="1" width="3.5" speed="14" spreadType="center"/>
  <edge id="near_path" from="near_w" to="near_e" numLanes="1" width="0.7" speed="5" allow="pedestrian" spreadType="center"/>
  <edge id="far_path" from="far_e" to="far_w" numLanes="1" width="0.7" speed="5" allow="pedestrian" spreadType="center"/>
</edges>
