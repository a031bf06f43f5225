# Paper Fig. 12: the ego drives a left-hand circle (R = 35 m) at 20 km/h; a pole 2.5 m outside
# the lane centre is in the tracking grid for about 3.5 s.
name: circular_static
sumo:
  config: circular_static.sumocfg
  ego: ego
  seed: 1
  speed_profiles:
    ego: [[0, 5.5556]]
frames: 200                  # 10 s
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
static_obstacles:
  # At 22 deg below east on radius 37.5 m: in the grid from frame ~42 to ~116.
  - { id: pole, type: pole, x: 34.7694, y: -14.0477, heading_deg: 0, length_m: 0.3, width_m: 0.3, height_m: 2.5 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.pole.speed_mae_kmh, max: 1.0 }
  - { metric: objects.pole.static_label_fraction, min: 0.9 }   # "labelled static"
panel_frames: [60, 100]
