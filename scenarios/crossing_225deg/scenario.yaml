# The crossing family (scenarios/crossing) at heading 225 deg and 40 km/h, standing ego, stereo sensor:
# one case of issue 25's bounds on the object layer (docs/tracks.md, "The crossing family"); each
# expected failure gives its figure over seeds 1-5 and what was measured of its cause.
name: crossing_225deg
sumo: { generator: straight_path, seed: 1 }
parameters: { heading_deg: 225, speed_kmh: 40, distance_m: 15, offset_m: auto, ego_speed_kmh: 0 }
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.target.track.speed_mae_all_kmh, max: 2.0,
      expect_fail: "4.01 km/h (3.94-4.03) over seeds 1-5: its first three frames after the first start 31, 14 and 11 km/h off (1.5 of the mean) and its last ten, leaving the view, 5.4 km/h (seed 1)" }
  - { metric: objects.target.track.speed_mae_kmh, max: 1.0,
      expect_fail: "2.54 km/h (2.48-2.79) over seeds 1-5: the frames where the car leaves the view" }
  - { metric: objects.target.track.speed_converge_frames, max: 15,
      expect_fail: "16 frames (14-17) over seeds 1-5" }
  - { metric: objects.target.track.orientation_mae_deg, max: 1.5,
      expect_fail: "1.87 deg (1.76-1.95) over seeds 1-5" }
  - { metric: objects.target.track.id_switches, max: 0 }
