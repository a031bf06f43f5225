# A car crossing the view on a straight road, from a standing or moving ego (the issue's
# "moving objects" family; DESIGN.md §3 frames). The SUMO inputs are generated from the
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
checks:
  - { metric: objects.target.speed_mae_all_kmh, max: 1.0 }
  - { metric: objects.target.speed_converge_frames, max: 10 }
  - { metric: objects.target.orientation_motion_mae_deg, max: 1.0 }
