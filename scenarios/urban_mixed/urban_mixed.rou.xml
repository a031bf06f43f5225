<!-- Timing (speeds scripted in scenario.yaml): the ego (front at y = 0, 3 m/s north) stays
     below y = 31. Outgoing out_1/out_2 (8 m/s) clear y = 40 by t = 4.4 s; incoming in_1 (10 m/s,
     front at y = 60) passes y = 40 at t = 2 s, in_2 (front at y = 120) at t = 8 s. The walkers
     cross the south-bound lane during t = 3.2..7.3 s and the north-bound one during 5.8..10.2 s.
     Walk lengths are whole multiples of speed * dt: SUMO's nonInteracting model rounds a walk's
     duration up to whole steps, which would otherwise make them slower than their maxSpeed.
     Two persons stand beside the crossing (sidewalk positions 41.5 and 38.5: y = 38.5 and 41.5);
     one car is parked at the roadside (no insertion checks; it departs one step before the others, so it is parked from frame 0). -->
<routes>
  <vType id="car" vClass="passenger" length="4.5" width="1.8" height="1.5" maxSpeed="20" sigma="0" speedDev="0"/>
  <vType id="walker_fast" vClass="pedestrian" length="0.25" width="0.5" height="1.75" maxSpeed="1.2" speedDev="0"/>
  <vType id="walker_slow" vClass="pedestrian" length="0.25" width="0.5" height="1.65" maxSpeed="1.1" speedDev="0"/>
  <route id="north_route" edges="north"/>
  <route id="south_route" edges="south"/>
  <vehicle id="parked" type="car" route="north_route" depart="0" departPos="stop" insertionChecks="none">
    <stop parkingArea="parking" duration="100000" parking="true"/>
  </vehicle>
  <person id="walker_1" type="walker_fast" depart="0" departPos="2">
    <walk edges="crossing" arrivalPos="18.98"/>
  </person>
  <person id="walker_2" type="walker_slow" depart="0" departPos="1">
    <walk edges="crossing" arrivalPos="18.985"/>
  </person>
  <person id="standing_1" type="walker_fast" depart="0" departPos="41.5">
    <stop lane="sidewalk_0" endPos="41.5" duration="100000"/>
  </person>
  <person id="standing_2" type="walker_slow" depart="0" departPos="38.5">
    <stop lane="sidewalk_0" endPos="38.5" duration="100000"/>
  </person>
  <!-- SUMO needs departures sorted by time: these come after the t = 0 ones above. -->
  <vehicle id="ego" type="car" route="north_route" depart="0.05" departPos="60" departSpeed="3"/>
  <vehicle id="out_1" type="car" route="north_route" depart="0.05" departPos="75" departSpeed="8"/>
  <vehicle id="out_2" type="car" route="north_route" depart="0.05" departPos="90" departSpeed="8"/>
  <vehicle id="in_1" type="car" route="south_route" depart="0.05" departPos="90" departSpeed="10"/>
  <vehicle id="in_2" type="car" route="south_route" depart="0.05" departPos="30" departSpeed="10"/>
</routes>
