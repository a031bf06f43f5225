<!-- The ego's road runs north to y = 2. Two parallel footpaths cross the view 10 m ahead,
     their centrelines 0.8 m apart (y = 10 and y = 10.8), one walked eastwards, one westwards. -->
<nodes>
  <node id="ego_s" x="0" y="-40" type="priority"/>
  <node id="ego_n" x="0" y="2" type="priority"/>
  <node id="near_w" x="-8" y="10" type="priority"/>
  <node id="near_e" x="8" y="10" type="priority"/>
  <node id="far_e" x="8" y="10.8" type="priority"/>
  <node id="far_w" x="-8" y="10.8" type="priority"/>
</nodes>
