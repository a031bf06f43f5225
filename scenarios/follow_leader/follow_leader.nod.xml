<!-- A straight 600 m road heading east. -->
<nodes>
  <node id="west" x="0" y="0" type="priority"/>
  <node id="east" x="600" y="0" type="priority"/>
</nodes>
