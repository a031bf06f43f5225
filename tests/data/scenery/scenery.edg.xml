<edges>
    <edge id="road" from="west" to="east" numLanes="2" speed="13.89"/>
</edges>
