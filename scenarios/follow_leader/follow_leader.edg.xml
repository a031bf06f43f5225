<edges>
  <edge id="road" from="west" to="east" numLanes="1" width="3.5" speed="20" spreadType="center"/>
</edges>
