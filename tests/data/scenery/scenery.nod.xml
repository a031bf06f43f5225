<!-- A straight two-lane road along +x (east), 300 m: lanes at y = -4.8 (lane 0) and -1.6 (lane 1). -->
<nodes>
    <node id="west" x="0" y="0"/>
    <node id="east" x="300" y="0"/>
</nodes>
