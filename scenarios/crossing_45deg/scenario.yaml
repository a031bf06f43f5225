# The crossing family (scenarios/crossing) at heading 45 deg and 40 km/h, standing ego, stereo sensor:
# one case of issue 25's bounds on the object layer (docs/tracks.md, "The crossing family"); each
# expected failure gives its figure over seeds 1-5 and what was measured of its cause.
name: crossing_45deg
sumo: { generator: straight_path, seed: 1 }
parameters: { heading_deg: 45, speed_kmh: 40, distance_m: 15, offset_m: auto, ego_speed_kmh: 0 }
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.target.track.speed_mae_all_kmh, max: 2.0,
      expect_fail: "below the sensor's floor: 3.85 km/h (3.84-3.89) over seeds 1-5. The car enters at the image's left edge, where SGBM gives no depth in the first 64 columns: in its second visible frame its nearest corner is at column 56 (no stereo point of it), its third is its first measurement, and a velocity needs two. Those two frames count 40 km/h each for any estimator, 80 / 38 frames = 2.11 km/h on every seed; the next six start 5-14 km/h slow (its near face seen in depth)" }
  - { metric: objects.target.track.speed_mae_kmh, max: 1.0 }
  - { metric: objects.target.track.speed_converge_frames, max: 15 }
  - { metric: objects.target.track.orientation_mae_deg, max: 1.5 }
  - { metric: objects.target.track.id_switches, max: 0 }
