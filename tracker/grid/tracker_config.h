#pragma once
// One configuration for the particle grid tracker, a default on every field (the paper's and
// the journal version's values). Each field is declared once more, with its key, range, unit and
// doc, in tracker_parameters() (tracker_config.cpp): `--set tracker.<field>=value`, the scenario's
// tracker: block, validation and `pgt params tracker.` all read that table. A new field is its
// member here plus one line there.
#include <cstdint>
#include <optional>

#include "tracker/grid/grid_geometry.h"
#include "params/parameter_table.h"

namespace pgt::grid {

struct TrackerConfig {
  GridGeometry grid;                 // paper section III: 400 x 128 cells of 0.1 m
  int particles_per_cell = 50;       // N_C, eq. 1 and 12

  // Process noise Q of eq. 8 as random-walk densities: the per-frame sigma is density * sqrt(dt),
  // so Q does not change meaning with the frame rate. The journal version's per-frame 0.1 m and
  // 1 m/s at 10 frames/s are 0.316 and 3.16 here; on the analytical tests (tests/tracker/grid) they gave
  // cell speeds twice as noisy as these defaults (static pole: mean 0.26 vs 0.11 m/s).
  double position_diffusion_m_per_sqrt_s = 0.1;
  double velocity_diffusion_mps_per_sqrt_s = 1.0;

  // Stereo uncertainty of the measurement model (eq. 15-17).
  double baseline_m = 0.30;
  double focal_px = 600.0;
  double disparity_sigma_px = 0.25;
  double camera_x_m = 0.0;           // lateral position of the left camera in the grid frame
  int min_window_half_rows = 0;      // lower bounds on the eq. 18 window half-sizes, in cells
  int min_window_half_cols = 0;
  double likelihood_floor = 0.01;    // w_occ and w_free are clamped to [floor, 1 - floor]

  // The journal version's additions, each switchable (model=seed turns all three off).
  bool use_visibility = true;        // unobservable or obstructed cells: w_occ = w_free = 0.5
  double occlusion_bin_deg = 0.25;   // angular resolution of the polar occlusion scan
  double occlusion_margin_m = 0.3;   // a cell is obstructed this far behind the first hit ...
  double occlusion_margin_sigmas = 2.0;  // ... plus this many sigma_z at its range
  bool use_distance_cue = true;      // second cue: distance to the nearest raw-occupied cell
  double distance_cue_sigma_scale = 1.0;  // its Gaussian's width in units of the cell's sigma
  bool use_particle_age = true;      // only particles older than two cycles give the cell speed
  int min_particle_age = 3;          // cycles survived

  // Continuous initialisation (section VII).
  int init_particles_per_cell = 5;
  double init_min_p_occupied = 0.05; // p(m|occ) needed to seed an empty measured cell (far
                                     // windows are 25 rows deep: an ideal thin face gives ~0.05)
  double init_vx_min_mps = -10.0, init_vx_max_mps = 10.0;
  double init_vz_min_mps = -20.0, init_vz_max_mps = 20.0;
  // Forward speeds of new particles and the ego's own speed v (the odometry's, this frame): the
  // papers' fixed range [init_vz_min, init_vz_max] (kFixed), or, a departure for road speeds (the
  // range is ground speed, and a car the ego follows at 100 km/h moves at 27.8 m/s), that range
  // widened to span the static world and the ego's speed ([min + min(0, v), max + max(0, v)],
  // kSpanEgo), both ways ([min - |v|, max + |v|]: oncoming traffic too, kSpanBothWays), or half of
  // the new particles shifted by v (around the static world or the ego's velocity, kMixtureEgo), or
  // the fixed range's particles plus as many again shifted by v (kAddEgo). A standing ego gets the
  // fixed range whatever this says, draw for draw.
  enum class InitAroundEgo { kFixed, kSpanEgo, kSpanBothWays, kMixtureEgo, kAddEgo };
  InitAroundEgo init_vz_around_ego = InitAroundEgo::kFixed;

  // Cell estimates.
  double occupied_threshold = 0.5;       // occupancy (eq. 1) above which a cell gets a speed label
  double dynamic_sigma_factor = 2.0;     // static when |v| < factor * std on both axes
  double min_dynamic_speed_mps = 0.0;    // and, optionally, when the mean speed is below this
  int min_particles_for_velocity = 2;    // particles needed for a cell speed

  // The third model, "noise_aware" (model=noise_aware sets these, seed and journal turn them off): departures
  // from both papers, each switchable and measured on its own (tests/tracker/grid, the suite).
  // Births in proportion to measured occupancy the persistent particles do not explain (Nuss et
  // al.'s DOGM): a cell's prior occupancy N_OC / N_C gains the birth mass p_B (1 - N_OC / N_C), and
  // eq. 13's posterior with that prior is split between persistent particles and new ones; 0 = the
  // paper's continuous initialisation (section VII) instead.
  double birth_probability = 0.0;
  double birth_speed_max_mps = 20.0;  // new particles: speed uniform in [0, max], heading uniform
  // Cells that carry no information (w_occ = w_free: out of view, obstructed) keep each particle
  // with this probability per cycle (DOGM's survival p_S), so their population decays instead of
  // staying; 1 = kept, as the papers do.
  double survival_probability = 1.0;
  // A cell is dynamic only when its velocity also stands out of what the stereo noise alone gives
  // a track of this duration: |v| along the ray >= dynamic_sigma_factor * sqrt(12 / N) sigma_z / T
  // (the least-squares slope of N = T / dt positions, each with eq. 15's sigma_z), and likewise
  // across the ray with sigma_x; 0 = off.
  double dynamic_resolution_s = 0.0;
  // Manoeuvre-aware process noise: a road user changes its speed along its heading far more than
  // it slips sideways, so moving particles get this much more velocity diffusion along their own
  // direction of motion, weighted by |v|^2 / (|v|^2 + (2 m/s)^2) (none for static cells, most of
  // it above walking speed); 0 = eq. 8's isotropic Q alone.
  double along_track_diffusion_mps_per_sqrt_s = 0.0;

  // The seed of the tracker's generator. The tracker takes its generator from its caller
  // (ParticleGrid(config, rng)) and reads nothing here: the pipeline seeds it with this (the run's
  // seed unless tracker.seed is set), so that a run's settings say which stream it drew.
  std::uint64_t seed = 1;
};

// Every settable key, "tracker.<field>" ("tracker.grid.rows"), plus "tracker.model" = seed|journal,
// which sets the three journal switches at once.
const params::ParameterTable<TrackerConfig>& tracker_parameters();

// nullopt when valid: every field in its declared range, then the rules between fields.
std::optional<params::ParameterError> validate(const TrackerConfig& config);

}  // namespace pgt::grid
