# The ego drives at 40 km/h; a car at 50 km/h in the left lane changes into the ego's lane ahead,
# 15 m ahead halfway through its 3 s lane change. Generated at run time (scenario_generator.h,
# lane_change): the run is 1.5 s before the change, the change, 2.5 s after.
name: cut_in
sumo: { generator: lane_change, seed: 1 }
parameters: { ego_speed_kmh: 40, speed_kmh: 50, gap_m: 15, offset_m: -3.5, change_s: 3 }
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.target.speed_mae_all_kmh, max: 1.5,
      expect_fail: "the estimate starts at the ego's 40 km/h, reaches 47-48 km/h after 1.5 s and stays 2-3 km/h slow through the lane change: median 2.9 km/h (2.4-3.9) over seeds 1-5, counted from its second frame" }
# The object layer (docs/tracks.md): issue 25's bounds, stereo, median over seeds 1-5.
  - { metric: objects.target.track.speed_mae_all_kmh, max: 1.5 }
  - { metric: objects.target.track.id_switches, max: 0 }
