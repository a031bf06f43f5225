# The default crossing (135 deg, 40 km/h, standing ego) seen by a camera with 2 grey levels of read
# noise (docs/robustness.md), so that each seed draws its own image noise and seeds 1-5 are five
# samples of the sensor, not one: the object layer's crossing bounds (issue 25) under a realistic
# camera (docs/tracks.md, "Beyond the scenarios").
name: crossing_noisy
sumo: { generator: straight_path, seed: 1 }
parameters: { heading_deg: 135, speed_kmh: 40, distance_m: 15, offset_m: auto, ego_speed_kmh: 0 }
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0, read_noise_grey: 2 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.target.track.speed_mae_all_kmh, max: 2.0 }
  - { metric: objects.target.track.speed_mae_kmh, max: 1.0 }
  - { metric: objects.target.track.speed_converge_frames, max: 15 }
  - { metric: objects.target.track.orientation_mae_deg, max: 1.5 }
  - { metric: objects.target.track.id_switches, max: 0 }
