<!-- The ego in lane 0 at x = 5 m; a car ahead of it in lane 0 and a truck in lane 1, both with their
     front bumpers at x = 35 m. Sizes are the vTypes' (the sim must take them, not a default). -->
<routes>
    <vType id="car" vClass="passenger" length="4.5" width="1.8" height="1.5" maxSpeed="10" sigma="0" speedDev="0"/>
    <vType id="truck" vClass="truck" length="12" width="2.5" height="3.6" maxSpeed="10" sigma="0" speedDev="0"/>
    <route id="east" edges="road"/>
    <vehicle id="ego" type="car" route="east" depart="0" departPos="5" departLane="0" departSpeed="0"/>
    <vehicle id="car" type="car" route="east" depart="0" departPos="35" departLane="0" departSpeed="0"/>
    <vehicle id="truck" type="truck" route="east" depart="0" departPos="35" departLane="1" departSpeed="0"/>
</routes>
