# The crossing family (scenarios/crossing) at heading 270 deg and 40 km/h, standing ego, stereo sensor:
# one case of issue 25's bounds on the object layer (docs/tracks.md, "The crossing family"); each
# expected failure gives its figure over seeds 1-5 and what was measured of its cause.
name: crossing_270deg
sumo: { generator: straight_path, seed: 1 }
parameters: { heading_deg: 270, speed_kmh: 40, distance_m: 15, offset_m: auto, ego_speed_kmh: 0 }
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.target.track.speed_mae_all_kmh, max: 6.0,
      expect_fail: "7.64 km/h (7.45-7.75) over seeds 1-5: the car drives straight at the camera from 42 m, seen at its front face only, whose disparity SGBM locks to whole pixels (a step is 8.9 m of depth at 40 m, one every 16 frames at 40 km/h); its first nine frames are 25-37 km/h off (seed 1), the next eleven 10-21, its last ten 0.1-2.4; a least-squares fit of its own points gives 8.73 from their nearest depth, 5.87 from their median (docs/tracks.md, Bounds)" }
  - { metric: objects.target.track.id_switches, max: 0 }
