<!-- The ego drives the arc at a constant 20 km/h (scripted in scenario.yaml); no other traffic. -->
<routes>
  <vType id="car" vClass="passenger" length="4.5" width="1.8" height="1.5" maxSpeed="20" sigma="0" speedDev="0"/>
  <route id="r" edges="arc"/>
  <vehicle id="ego" type="car" route="r" depart="0" departPos="5" departSpeed="5.5556"/>
</routes>
