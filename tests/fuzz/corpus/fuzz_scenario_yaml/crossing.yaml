# A car crossing the view on a straight road, from a standing or moving ego (the issue's
# "moving objects" family; frames: docs/architecture.md). The SUMO inputs are generated from the
# parameters at run time (evaluation/pipeline/scenario_generator.h, straight_path): the car passes
# the point (offset_m, distance_m) of the ego frame heading heading_deg; the run lasts from its
# front entering the view to its rear leaving it. Default case: the paper's crossing heading
# (135 deg: left and away) at 40 km/h, standing ego. Try --set param.heading_deg=45,
# --set param.speed_kmh=60, --set param.ego_speed_kmh=30.
name: crossing
sumo: { generator: straight_path, seed: 1 }
parameters: { heading_deg: 135, speed_kmh: 40, distance_m: 15, offset_m: auto, ego_speed_kmh: 0 }
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50 }
# The issue's bounds for the default case (stereo, median over the seeds). Measured with seeds 1-3
# (journal model, N_C = 50) when the scenario was added; README lists the other headings and speeds.
checks:
  - { metric: objects.target.speed_mae_all_kmh, max: 1.0,
      expect_fail: "the grid speed has no estimate for 3 frames, starts near 15 km/h and is still 2-4 km/h slow when the car leaves the view after 39 frames: median 12.3 km/h (12.2-12.8)" }
  - { metric: objects.target.speed_converge_frames, max: 10,
      expect_fail: "the speed never stays within 2 km/h of 40 km/h for 10 frames in the car's 39 frames in view (seeds 1-3: never)" }
  - { metric: objects.target.orientation_motion_mae_deg, max: 1.0,
      expect_fail: "the grid velocity's direction is off by a few degrees while the speed builds up: median 2.8 deg (2.3-11.6)" }
