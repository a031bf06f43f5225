# Paper Fig. 13-14: two pedestrians walk across the view 10 m ahead in opposite directions
# and pass each other 0.8 m apart (centre to centre) at t = 5 s; the near one hides the far one.
name: pedestrians_passing
sumo:
  config: pedestrians_passing.sumocfg
  ego: ego
  seed: 1
  speed_profiles:
    ego: [[0, 0]]
frames: 200                  # 10 s
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.ped_east.speed_mae_kmh, max: 1.5 }
  - { metric: objects.ped_west.speed_mae_kmh, max: 1.5 }
  # Paper Fig. 13-14: with motion in the labelling, the two are separate objects while they are
  # close (reconstruction.close_pairs_separated_no_motion reports the same run without it).
  - { metric: reconstruction.close_pairs_separated, min: 0.9 }
panel_frames: [80, 100, 120]
