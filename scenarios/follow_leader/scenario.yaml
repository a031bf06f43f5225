# Paper Fig. 11: the ego follows the leader at matched speed, 12 m gap (front bumper to rear).
# Both drive the same scripted profile: 20 km/h, up to 50 km/h in 4 s, hold 5 s, down to 25 km/h.
name: follow_leader
sumo:
  config: follow_leader.sumocfg
  ego: ego
  seed: 1
  speed_profiles:            # [time_s, speed_mps], piecewise linear
    ego:    [[0, 5.5556], [1, 5.5556], [5, 13.8889], [10, 13.8889], [14, 6.9444], [16, 6.9444]]
    leader: [[0, 5.5556], [1, 5.5556], [5, 13.8889], [10, 13.8889], [14, 6.9444], [16, 6.9444]]
frames: 320                  # 16 s at 20 Hz
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: objects.leader.speed_lag_frames, max: 10 }
  - { metric: objects.leader.speed_mae_kmh, max: 1.0,
      expect_fail: "the constant-velocity model lags the 2.1 and 1.7 m/s2 ramps by 3.2 and 2.1 km/h: 1.62-1.67 km/h over seeds 1-5" }
# The object layer (docs/tracks.md): issue 25's bounds, stereo, median over seeds 1-5.
  - { metric: objects.leader.track.speed_mae_kmh, max: 0.6 }
  - { metric: objects.leader.track.speed_lag_frames, max: 6 }
  - { metric: objects.leader.track.id_switches, max: 0 }
panel_frames: [20, 150, 300]
