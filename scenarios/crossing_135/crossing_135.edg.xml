<edges>
  <edge id="ego_road" from="ego_s" to="ego_n" numLanes="1" width="3.5" speed="14" spreadType="center"/>
  <edge id="cross" from="cross_se" to="cross_nw" numLanes="1" width="3.5" speed="14" spreadType="center"/>
</edges>
