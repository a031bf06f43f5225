# Motorway traffic at road speeds (issue 25, part 4): the ego drives north at 100 km/h in its lane;
# a car ahead in that lane (vehicle ahead, 100 km/h, its rear 30 m ahead), one overtaking in the
# next lane to the left at 130 km/h (vehicle overtaker, starting 5 m behind the ego's front and
# passing into view after 1.35 s) and one oncoming beyond a 1 m median at 100 km/h (vehicle
# oncoming, 8 m left of the ego's lane, 200 km/h closing speed: in view for 10 frames from 3 s).
# Generated at run time (evaluation/pipeline/scenario_generator.h, highway): the run lasts until
# the overtaker has left the 40 m grid (115 frames). The grid is the default's 128 x 400 cells
# shifted 3.2 m left (x -9.6 .. 3.2 m; same cost) so that the oncoming lane lies in it.
# Try --set param.ahead_speed_kmh=80, --set param.overtake_speed_kmh=160, --set param.ego_speed_kmh=0.
name: highway
sumo: { generator: highway, seed: 1 }
parameters: { ego_speed_kmh: 100, ahead_speed_kmh: 100, gap_m: 30, overtake_speed_kmh: 130, overtake_start_m: -5,
              oncoming_speed_kmh: 100, oncoming_offset_m: -8, oncoming_enter_s: 3 }
dt: 0.05
sensor: stereo
camera: { width: 640, height: 480, focal_px: 600, baseline_m: 0.30, height_m: 1.3, pitch_deg: 0.0 }
odometry: { speed_noise_mps: 0.0, yaw_rate_noise_dps: 0.0 }
tracker: { particles_per_cell: 50, grid.x_min_m: -9.6 }
# The issue's bounds on the grid's estimates (stereo, median over seeds 1-5); the object layer's
# track.* checks come with it. Measured with the default (journal) model, whose new particles are
# born with forward ground speeds in [-20, 20] m/s; docs/models.md ("Births at road speeds") has
# tracker.init_vz_around_ego, which widens that range by the ego's speed.
checks:
  - { metric: objects.ahead.speed_mae_kmh, max: 2.0,
      expect_fail: "births in [-20, 20] m/s, the car moves at 27.8: no cell ever carries its speed, no estimate after a lag (seeds 1-5); with tracker.init_vz_around_ego=both_ways 0.37 km/h (0.26-0.40)" }
  - { metric: objects.ahead.speed_lag_frames, max: 20,
      expect_fail: "never within 2 km/h (births in [-20, 20] m/s; seeds 1-5); with init_vz_around_ego=both_ways 7 frames (5-10)" }
  - { metric: objects.overtaker.speed_mae_kmh, max: 2.0,
      expect_fail: "births in [-20, 20] m/s against its 36.1: median 71.7 km/h (70.8-73.4); with init_vz_around_ego=both_ways 1.45 (1.25-4.33)" }
  - { metric: objects.overtaker.speed_lag_frames, max: 20,
      expect_fail: "never within 2 km/h with births in [-20, 20] m/s; with init_vz_around_ego=both_ways 48-63 frames (never on seed 1): the grid speed runs 2-4 km/h slow for about 40 frames while the car passes the ego's side" }
  - { metric: objects.oncoming.speed_mae_all_kmh, max: 15,
      expect_fail: "11 frames in view at 200 km/h closing speed, the first 5 without an estimate (particles vote from their third cycle: about 45 km/h of the mean alone); median 73.6 km/h (72.1-76.7), with init_vz_around_ego=both_ways 59.6 (54.9-64.1)" }
# The object layer (docs/tracks.md): issue 25's bounds, stereo, median over seeds 1-5.
  - { metric: objects.ahead.track.speed_mae_kmh, max: 2.0 }
  - { metric: objects.ahead.track.speed_lag_frames, max: 20 }
  - { metric: objects.overtaker.track.speed_mae_kmh, max: 2.0 }
  - { metric: objects.overtaker.track.speed_lag_frames, max: 20 }
  - { metric: objects.oncoming.track.speed_mae_all_kmh, max: 15,
      expect_fail: "31.4 km/h (28.4-31.7) over seeds 1-5. Visible for 11 frames at 200 km/h closing speed, but the overtaker hides it until 37 m (with camera.max_range_m=60 it is seen at 58 m, then hidden from 56 m): its first measurement is its second visible frame, which so has no estimate, and the next reads 8 km/h from two positions at 37 and 34 m (seed 1; true 100). Those two frames alone are 19.2 km/h of the mean: the bound leaves 150 km/h of error to its 10 frames and they take 192. Then 61, 98, 131, 121, 113, 106, 104 and 104 km/h. An unbiased least-squares fit of its near face's 9 positions (35 to 13 m) with the measured face noise of 0.3 px has an expected mean error of 39 km/h; the velocity's prior spread along the ego's road (objects.init_speed_ego_factor) reads below that, 38.6 without it (docs/tracks.md)" }
  - { metric: objects.ahead.track.id_switches, max: 0 }
  - { metric: objects.overtaker.track.id_switches, max: 0 }
