# crossing_180deg (the car crossing broadside, right to left, 40 km/h, standing ego) seen by a camera
# with 2 grey levels of read noise (docs/robustness.md): each seed draws its own image noise. The
# object layer's crossing bounds (issue 25); each expected failure gives its figure over seeds 1-5
# and what was measured of its cause (docs/tracks.md, "Beyond the scenarios").
name: crossing_180deg_noisy
sumo: { generator: straight_path, seed: 1 }
parameters: { heading_deg: 180, speed_kmh: 40, distance_m: 15, offset_m: auto, ego_speed_kmh: 0 }
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0, read_noise_grey: 2 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.target.track.speed_mae_all_kmh, max: 2.0,
      expect_fail: "2.26 km/h (2.02-3.98) over seeds 1-5, 1.53 without the noise: seen broadside, the car's depth smear makes its box 4.6-5.6 x 2.9-5.2 m (median from its tenth frame; 4.7 x 2.9 without the noise, truly 4.5 x 1.8); the far end across it, seen along its grazing rear face, carries that smear into the track, whose speed is 3-7 km/h off in stretches of 3-5 frames after its first eight" }
  - { metric: objects.target.track.speed_mae_kmh, max: 1.0,
      expect_fail: "1.90 km/h (0.81-4.13) over seeds 1-5, 0.67 without the noise: the smear of the car's width along the ray, as for speed_mae_all_kmh" }
  - { metric: objects.target.track.speed_converge_frames, max: 15,
      expect_fail: "converges on seeds 1, 2 and 5 only, in 19, 14 and 20 frames (never on 3 and 4), in 9 frames without the noise: speed and heading hold within 2 km/h and 5 deg for 10 frames late or never, the smear of the car's width along the ray moving its box" }
  - { metric: objects.target.track.orientation_mae_deg, max: 1.5,
      expect_fail: "4.12 deg (0.36-7.14) over seeds 1-5, 0.74 without the noise: the velocity takes the smear of the far end across the car" }
  - { metric: objects.target.track.id_switches, max: 0 }
