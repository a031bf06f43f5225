# Paper Fig. 15-16: a car crosses 20 m ahead of the standing ego, heading 135 deg in the ego
# frame (moving left and away), at 20 km/h.
name: crossing_135
sumo:
  config: crossing_135.sumocfg
  ego: ego
  seed: 1
  speed_profiles:
    ego: [[0, 0]]
    crosser: [[0, 5.5556]]
frames: 150                  # 7.5 s
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
# The paper's 133.83 ± 3.39°, held on each of seeds 1-5 (over: every).
  - { metric: objects.crosser.orientation_motion_mean_deg, min: 133.8, max: 136.2, over: every,
      expect_fail: "seed 5 gives 133.78 deg, 0.02 deg under the bound (seeds 1-5: 133.78-136.00)" }
  - { metric: objects.crosser.orientation_motion_std_deg, max: 3.4, over: every,
      expect_fail: "single frames far off in the car's first 15 frames in view give 2.6-10.1 deg over seeds 1-5 (3.7 on seed 1)" }
panel_frames: [50, 80]
