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
      expect_fail: "3.46 km/h (3.42-3.49) over seeds 1-5: its first three frames after the first start 30, 15 and 15 km/h off (1.6 of the mean) and frames 9-17 run 3-4.5 km/h slow (seed 1): the track's nearest corner sits 0.55-0.96 px of disparity nearer the camera than the car's (1.11 m at 17.6 m, 0.63 m at 14.1 m), a bias nearly constant in disparity and so shrinking in depth as the car approaches: the corner closes 4 km/h slower along the ray. With sensor=ideal the track converges in 8 frames (docs/tracks.md, Bounds)" }
  - { metric: objects.target.track.speed_mae_kmh, max: 1.0 }
  - { metric: objects.target.track.speed_converge_frames, max: 15,
      expect_fail: "18 frames on every seed of 1-5: 3-4.5 km/h slow until frame 17 (seed 1), its nearest corner biased towards the camera by about 0.6 px of disparity, which shrinks in depth as the car approaches (as for speed_mae_all_kmh)" }
  - { metric: objects.target.track.orientation_mae_deg, max: 1.5,
      expect_fail: "2.02 deg (2.01-2.03) over seeds 1-5: the heading runs 2-3 deg low (222-223.5 deg) from frame 8 to 21 and 4-5 deg low as the car leaves the view (seed 1): the velocity along the ray is the slow one (the corner's depth bias, as for speed_mae_all_kmh), across it the track follows" }
  - { metric: objects.target.track.id_switches, max: 0 }
