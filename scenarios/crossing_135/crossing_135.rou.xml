<!-- The ego stands still with its front bumper at (0, 0) facing north; the crosser drives
     north-west at 20 km/h (scripted in scenario.yaml): in the ego frame it moves left and away, 135 deg. -->
<routes>
  <vType id="car" vClass="passenger" length="4.5" width="1.8" height="1.5" maxSpeed="20" sigma="0" speedDev="0"/>
  <route id="ego_route" edges="ego_road"/>
  <route id="cross_route" edges="cross"/>
  <vehicle id="ego" type="car" route="ego_route" depart="0" departPos="40" departSpeed="0"/>
  <vehicle id="crosser" type="car" route="cross_route" depart="0" departPos="40" departSpeed="5.5556"/>
</routes>
