<additional>
  <!-- Roadside parking beside the north-bound lane at y = 18..25 (lane positions 78..85). -->
  <parkingArea id="parking" lane="north_0" startPos="78" endPos="85" roadsideCapacity="1"/>
</additional>
