<!-- Driver randomness off (sigma, speedDev); both speeds are scripted by scenario.yaml's
     speed_profiles with the same profile, so the gap stays constant: the ego's front bumper
     is 12 m behind the leader's rear (leader front at 20 + 12 + 4.5 m). -->
<routes>
  <vType id="car" vClass="passenger" length="4.5" width="1.8" height="1.5" maxSpeed="20" sigma="0" speedDev="0"/>
  <route id="r" edges="road"/>
  <vehicle id="ego" type="car" route="r" depart="0" departPos="20" departSpeed="5.5556"/>
  <vehicle id="leader" type="car" route="r" depart="0" departPos="36.5" departSpeed="5.5556"/>
</routes>
