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
      expect_fail: "3.46 km/h (3.40-3.48) over seeds 1-5: its first three frames after the first start 30, 15 and 15 km/h off (1.6 of the mean) and frames 8-17 run 3-6 km/h slow (seed 1): the front end the track measures (where 25 points are reached, objects.face_end_rank_points) lies 0.45-1.0 m ahead of the car at 20-21 m (frames 4-9) and 0.17-0.39 m ahead at 16-19 m (frames 10-17). An end is the edge of points smeared along the ray (1 px is 2.2 m of depth at 20 m; SGBM's error at the car's front corner has a median of -0.1 px and a 90th percentile of up to +0.5 px, frame 13), and the smear shrinks as z^2: as the car approaches, its front end falls back onto it and reads slow. With sensor=ideal the track converges in 8 frames (docs/tracks.md, Bounds)" }
  - { metric: objects.target.track.speed_mae_kmh, max: 1.0 }
  - { metric: objects.target.track.speed_converge_frames, max: 15,
      expect_fail: "18 frames on every seed of 1-5: 3-6 km/h slow until frame 17 (seed 1), its front end falling back onto the car as the depth smear it is measured from shrinks (as for speed_mae_all_kmh)" }
  - { metric: objects.target.track.orientation_mae_deg, max: 1.5 }
  - { metric: objects.target.track.id_switches, max: 0 }
