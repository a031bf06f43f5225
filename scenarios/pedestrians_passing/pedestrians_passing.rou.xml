<!-- The ego stands still, front bumper at (0, 0), facing north. The pedestrians start 1.5 m
     into their paths (x = -6.5 and x = +6.5) at 1.3 m/s and meet in front of the ego at t = 5 s,
     0.8 m apart: the near one (east-bound) hides the far one from the camera. Constant walking
     speed: speedDev 0 and the nonInteracting pedestrian model (sumocfg), which keeps them on
     their path centrelines. Walk length 14.3 m = 220 steps of 1.3 m/s * 0.05 s: the
     nonInteracting model rounds a walk's duration up to whole steps (other lengths walk slower). -->
<routes>
  <vType id="car" vClass="passenger" length="4.5" width="1.8" height="1.5" maxSpeed="20" sigma="0" speedDev="0"/>
  <vType id="walker" vClass="pedestrian" length="0.25" width="0.5" height="1.75" maxSpeed="1.3" speedDev="0"/>
  <route id="ego_route" edges="ego_road"/>
  <vehicle id="ego" type="car" route="ego_route" depart="0" departPos="40" departSpeed="0"/>
  <person id="ped_east" type="walker" depart="0" departPos="1.5">
    <walk edges="near_path" arrivalPos="15.8"/>
  </person>
  <person id="ped_west" type="walker" depart="0" departPos="1.5">
    <walk edges="far_path" arrivalPos="15.8"/>
  </person>
</routes>
