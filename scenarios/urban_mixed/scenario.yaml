# Paper Fig. 10: the ego drives north at 3 m/s in a two-way street; outgoing and incoming cars,
# a car parked at the roadside, a road sign, two persons standing and two walking across.
name: urban_mixed
sumo:
  config: urban_mixed.sumocfg
  ego: ego
  seed: 1
  speed_profiles:
    ego: [[0, 3]]
    out_1: [[0, 8]]
    out_2: [[0, 8]]
    in_1: [[0, 10]]
    in_2: [[0, 10]]
frames: 200                  # 10 s
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.05, yaw_rate_noise_dps: 0.1 }
static_obstacles:
  - { id: sign, type: sign, x: 5.2, y: 28, heading_deg: 90 }
tracker: { particles_per_cell: 50 }
checks:
  - { metric: grid.dynamic_tpr, min: 0.9 }
  - { metric: grid.dynamic_fpr, max: 0.05,
      expect_fail: "thin static objects beyond ~20 m (standing pedestrians) carry 5-20 km/h for seconds: 0.075-0.100 over seeds 1-5" }
# The object layer (docs/tracks.md): issue 25's bounds, stereo, median over seeds 1-5.
  - { metric: objects.in_1.track.speed_mae_kmh, max: 3.0 }
  - { metric: objects.in_2.track.speed_mae_kmh, max: 3.0 }
  - { metric: objects.in_1.track.id_switches, max: 0,
      expect_fail: "the incoming cars are seen at their front faces from 30-40 m (1 px of disparity is 5-9 m of depth there) and pass parked cars: their tracks are lost and restarted, 3 (2-5) over seeds 1-5" }
  - { metric: objects.in_2.track.id_switches, max: 0 }
panel_frames: [40, 100, 160]
