<!-- The ego's road runs north to y = 2; the crossing road runs north-west (135 deg from east)
     along x + y = 20, passing 20 m ahead of the ego. The two do not meet (no junction). -->
<nodes>
  <node id="ego_s" x="0" y="-40" type="priority"/>
  <node id="ego_n" x="0" y="2" type="priority"/>
  <node id="cross_se" x="40" y="-20" type="priority"/>
  <node id="cross_nw" x="-40" y="60" type="priority"/>
</nodes>
