# The ego drives at 40 km/h; a car approaches in the opposite lane (3.5 m to the left) at 40 km/h.
# Generated at run time (scenario_generator.h, straight_path at heading 270 deg); the run lasts
# while the car is in view (about 1.5 s at 80 km/h closing speed in the 40 m grid).
name: oncoming
sumo: { generator: straight_path, seed: 1 }
parameters: { heading_deg: 270, speed_kmh: 40, distance_m: 20, offset_m: -3.5, ego_speed_kmh: 40 }
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.target.speed_mae_all_kmh, max: 1.5,
      expect_fail: "approaching at 80 km/h closing speed the car is in view for 35 frames: 4 frames without an estimate, then 7-40 km/h, settling at 30-36 km/h: median 10.9 km/h (10.3-13.4) over seeds 1-5, counted from its second frame" }
# The object layer (docs/tracks.md): issue 25's bounds, stereo, median over seeds 1-5.
  - { metric: objects.target.track.speed_mae_all_kmh, max: 10 }
  - { metric: objects.target.track.id_switches, max: 0 }
