#include "tracker/grid/tracker_config.h"

namespace pgt::grid {
namespace {

using C = TrackerConfig;
using G = GridGeometry;
using params::number;

// The third model's departures from the journal version (tracker_config.h), at the values the
// suite measured; seed and journal set them to "off". Medians over seeds 1-5, stereo, journal ->
// this switch alone: dynamic_resolution_s 0.4: urban_mixed dynamic FPR 0.093 -> 0.066 (TPR 0.959 ->
// 0.943); along-track 1.5: follow_leader speed MAE 1.64 -> 1.33 km/h, NEES 6.5 -> 3.9 (pedestrians'
// speed MAE 0.33 -> 0.42); both: FPR 0.048 at TPR 0.942. Off here, measured worse or mixed: births
// p_B 0.1 (FPR 0.039 but TPR 0.79, crossing_135 std up to 11.5 deg, lag 4 -> 9 frames) and
// survival 0.98 (particles -15 %, tracking time -18 %, accuracy unchanged, crossing mean up to 136.8).
// init_vz_around_ego both_ways (births widened by the ego's speed both ways; docs/models.md, "Births
// at road speeds"): on noise_aware, highway's car ahead 0.47 km/h after a 10-frame lag (none
// without), oncoming car 73.7 -> 62.5 km/h over all frames; elsewhere no checked metric moved
// (oncoming's occupancy recall 0.20 -> 0.17). span, mixture and add measured worse on journal.
struct Departures {
  double birth_probability, birth_speed_max_mps, survival_probability, dynamic_resolution_s,
      along_track_diffusion_mps_per_sqrt_s;
  C::InitAroundEgo init_vz_around_ego;
};
constexpr Departures kNoiseAware{0.0, 20.0, 1.0, 0.4, 1.5, C::InitAroundEgo::kSpanBothWays};
constexpr Departures kOff{0.0, 20.0, 1.0, 0.0, 0.0, C::InitAroundEgo::kFixed};

void set_departures(C& c, const Departures& d) {
  c.init_vz_around_ego = d.init_vz_around_ego;
  c.birth_probability = d.birth_probability;
  c.birth_speed_max_mps = d.birth_speed_max_mps;
  c.survival_probability = d.survival_probability;
  c.dynamic_resolution_s = d.dynamic_resolution_s;
  c.along_track_diffusion_mps_per_sqrt_s = d.along_track_diffusion_mps_per_sqrt_s;
}
bool has_departures(const C& c, const Departures& d) {
  return c.birth_probability == d.birth_probability && c.birth_speed_max_mps == d.birth_speed_max_mps &&
         c.survival_probability == d.survival_probability && c.dynamic_resolution_s == d.dynamic_resolution_s &&
         c.along_track_diffusion_mps_per_sqrt_s == d.along_track_diffusion_mps_per_sqrt_s &&
         c.init_vz_around_ego == d.init_vz_around_ego;
}

std::string model_name(const C& c) {
  const bool journal = c.use_visibility && c.use_distance_cue && c.use_particle_age;
  if (journal && has_departures(c, kOff)) return "journal";
  if (journal && has_departures(c, kNoiseAware)) return "noise_aware";
  if (!c.use_visibility && !c.use_distance_cue && !c.use_particle_age && has_departures(c, kOff)) return "seed";
  return "custom";
}

std::optional<std::string> set_model(C& c, std::string_view value) {
  if (value != "seed" && value != "journal" && value != "noise_aware")
    return "expected seed, journal or noise_aware, got '" + std::string(value) + "'";
  c.use_visibility = c.use_distance_cue = c.use_particle_age = value != "seed";
  set_departures(c, value == "noise_aware" ? kNoiseAware : kOff);
  return std::nullopt;
}

}  // namespace

const params::ParameterTable<TrackerConfig>& tracker_parameters() {
  static const params::ParameterTable<C> table({
      params::custom<C>("tracker.model", "choice", "seed|journal|noise_aware", "-",
                        "seed: the seed paper's model; journal: occlusion, distance cue and particle age on; "
                        "noise_aware: journal plus the stereo-noise dynamic test, along-track process noise and births "
                        "widened by the ego's speed (init_vz_around_ego=both_ways) "
                        "(custom when the switches differ)",
                        set_model, model_name),
      number("tracker.grid.rows", &C::grid, &G::rows, "[1, 20000]", "cells", "rows along z, row 0 nearest the camera"),
      number("tracker.grid.cols", &C::grid, &G::cols, "[1, 20000]", "cells", "columns along x, column 0 leftmost"),
      number("tracker.grid.cell_size_m", &C::grid, &G::cell_size_m, "(0, inf)", "m", "cell side (DX = DZ)"),
      number("tracker.grid.z_min_m", &C::grid, &G::z_min_m, "(-inf, inf)", "m", "z of the near edge of row 0"),
      number("tracker.grid.x_min_m", &C::grid, &G::x_min_m, "(-inf, inf)", "m", "x of the left edge of column 0"),
      number("tracker.particles_per_cell", &C::particles_per_cell, "[1, 65535]", "particles",
             "N_C, the particles a fully occupied cell holds (eq. 1, 12)"),
      number("tracker.position_diffusion_m_per_sqrt_s", &C::position_diffusion_m_per_sqrt_s, "[0, inf)", "m/sqrt(s)",
             "process noise Q (eq. 8) on position, as a random-walk density: per-frame sigma = this * sqrt(dt)"),
      number("tracker.velocity_diffusion_mps_per_sqrt_s", &C::velocity_diffusion_mps_per_sqrt_s, "[0, inf)",
             "m/s/sqrt(s)", "process noise Q (eq. 8) on velocity, as a random-walk density"),
      number("tracker.baseline_m", &C::baseline_m, "(0, inf)", "m",
             "stereo baseline b of the measurement model (eq. 15); the run sets the camera's"),
      number("tracker.focal_px", &C::focal_px, "(0, inf)", "px",
             "focal length f of the measurement model (eq. 15); the run sets the camera's"),
      number("tracker.disparity_sigma_px", &C::disparity_sigma_px, "[0, inf)", "px", "disparity noise sigma_d (eq. 15)"),
      number("tracker.camera_x_m", &C::camera_x_m, "(-inf, inf)", "m", "lateral position of the left camera in the grid"),
      number("tracker.min_window_half_rows", &C::min_window_half_rows, "[0, inf)", "cells",
             "lower bound on the eq. 18 window half-height"),
      number("tracker.min_window_half_cols", &C::min_window_half_cols, "[0, inf)", "cells",
             "lower bound on the eq. 18 window half-width"),
      number("tracker.likelihood_floor", &C::likelihood_floor, "[0, 0.5)", "-",
             "w_occ and w_free are clamped to [floor, 1 - floor]"),
      params::flag("tracker.use_visibility", &C::use_visibility,
                   "journal: unobservable or obstructed cells get w_occ = w_free = 0.5"),
      number("tracker.occlusion_bin_deg", &C::occlusion_bin_deg, "(0, 10]", "deg",
             "angular resolution of the polar occlusion scan"),
      number("tracker.occlusion_margin_m", &C::occlusion_margin_m, "[0, inf)", "m",
             "a cell is obstructed this far behind the first raw-occupied cell ..."),
      number("tracker.occlusion_margin_sigmas", &C::occlusion_margin_sigmas, "[0, inf)", "sigma_z",
             "... plus this many sigma_z at its range"),
      params::flag("tracker.use_distance_cue", &C::use_distance_cue,
                   "journal: second cue, distance to the nearest raw-occupied cell"),
      number("tracker.distance_cue_sigma_scale", &C::distance_cue_sigma_scale, "(0, inf)", "sigma",
             "width of the distance cue's Gaussian in units of the cell's sigma"),
      params::flag("tracker.use_particle_age", &C::use_particle_age,
                   "journal: only particles older than min_particle_age give the cell speed"),
      number("tracker.min_particle_age", &C::min_particle_age, "[0, inf)", "cycles", "cycles a particle must survive"),
      number("tracker.init_particles_per_cell", &C::init_particles_per_cell, "[1, 65535]", "particles",
             "particles seeded in an empty measured cell (section VII); at most particles_per_cell"),
      number("tracker.init_min_p_occupied", &C::init_min_p_occupied, "[0, 1]", "-",
             "p(m|occ) an empty measured cell needs to be seeded"),
      number("tracker.init_vx_min_mps", &C::init_vx_min_mps, "(-inf, inf)", "m/s", "lowest lateral speed of new particles"),
      number("tracker.init_vx_max_mps", &C::init_vx_max_mps, "(-inf, inf)", "m/s", "highest lateral speed of new particles"),
      number("tracker.init_vz_min_mps", &C::init_vz_min_mps, "(-inf, inf)", "m/s", "lowest forward speed of new particles"),
      number("tracker.init_vz_max_mps", &C::init_vz_max_mps, "(-inf, inf)", "m/s", "highest forward speed of new particles"),
      params::choice("tracker.init_vz_around_ego", &C::init_vz_around_ego,
                     {{"fixed", C::InitAroundEgo::kFixed},
                      {"span", C::InitAroundEgo::kSpanEgo},
                      {"both_ways", C::InitAroundEgo::kSpanBothWays},
                      {"mixture", C::InitAroundEgo::kMixtureEgo},
                      {"add", C::InitAroundEgo::kAddEgo}},
                     "new particles' forward speed (m/s) and the ego's speed v: fixed, the init_vz range (the papers'); "
                     "span, widened to [min + min(0, v), max + max(0, v)]; both_ways, [min - |v|, max + |v|]; mixture, "
                     "half of them shifted by v; add, as many again shifted by v"),
      number("tracker.occupied_threshold", &C::occupied_threshold, "[0, 1]", "-",
             "occupancy (eq. 1) above which a cell gets a speed label"),
      number("tracker.dynamic_sigma_factor", &C::dynamic_sigma_factor, "[0, inf)", "sigma",
             "a cell is static when |v| < factor * std on both axes"),
      number("tracker.min_dynamic_speed_mps", &C::min_dynamic_speed_mps, "[0, inf)", "m/s",
             "a cell slower than this is static as well"),
      number("tracker.min_particles_for_velocity", &C::min_particles_for_velocity, "[1, inf)", "particles",
             "particles a cell needs for a speed estimate"),
      number("tracker.birth_probability", &C::birth_probability, "[0, 1)", "-",
             "DOGM births: p_B of the unexplained measured occupancy (0: section VII's initialisation)"),
      number("tracker.birth_speed_max_mps", &C::birth_speed_max_mps, "[0, inf)", "m/s",
             "new particles' speed, uniform in [0, this], heading uniform"),
      number("tracker.survival_probability", &C::survival_probability, "(0, 1]", "-",
             "particles kept per cycle in cells without information (DOGM's p_S; 1: all)"),
      number("tracker.dynamic_resolution_s", &C::dynamic_resolution_s, "[0, inf)", "s",
             "dynamic only when the speed stands out of a track this long's stereo noise (0: off)"),
      number("tracker.along_track_diffusion_mps_per_sqrt_s", &C::along_track_diffusion_mps_per_sqrt_s, "[0, inf)",
             "m/s/sqrt(s)", "extra velocity diffusion along a moving particle's heading (0: off)"),
      number("tracker.seed", &C::seed, "[0, inf)", "-", "seed of the tracker's random generator; the run sets --seed"),
  });
  return table;
}

std::optional<params::ParameterError> validate(const TrackerConfig& c) {
  if (auto error = tracker_parameters().check(c)) return error;
  auto fail = [](const char* key, const char* why) { return params::ParameterError{key, why}; };
  // 16 M cells (a 400 m x 400 m grid at 0.1 m) already holds 800 M particles at N_C = 50.
  if (static_cast<long long>(c.grid.rows) * c.grid.cols > 16'000'000LL)
    return fail("tracker.grid.rows", "rows x cols must be at most 16 000 000 cells");
  // The nearest-obstacle transform (measurement_model.cpp) packs cell coordinates in 16 bits.
  if (c.grid.rows + c.grid.cols >= 16000)
    return params::ParameterError{"tracker.grid.rows", std::to_string(c.grid.rows) + " + tracker.grid.cols " +
                                                           std::to_string(c.grid.cols) +
                                                           " must be below 16000 (the nearest-obstacle transform's 16-bit coordinates)"};
  if (c.init_particles_per_cell > c.particles_per_cell)
    return fail("tracker.init_particles_per_cell", "must be in [1, particles_per_cell]");
  if (c.init_vx_min_mps > c.init_vx_max_mps) return fail("tracker.init_vx_min_mps", "must not be above init_vx_max_mps");
  if (c.init_vz_min_mps > c.init_vz_max_mps) return fail("tracker.init_vz_min_mps", "must not be above init_vz_max_mps");
  return std::nullopt;
}

}  // namespace pgt::grid
