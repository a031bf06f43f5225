#include "tracker/grid/tracker_config.h"

#include <cmath>
#include <functional>
#include <sstream>

namespace pgt::grid {
namespace {

// One entry per settable field: how to read it as text and how to parse it back.
struct Field {
  std::string name;
  std::function<std::string(const TrackerConfig&)> get;
  std::function<bool(TrackerConfig&, const std::string&)> set;
};

template <typename T>
bool parse_number(const std::string& text, T& out) {
  std::istringstream in(text);
  T value{};
  in >> value;
  if (in.fail() || !(in >> std::ws).eof()) return false;
  out = value;
  return true;
}

bool parse_bool(const std::string& text, bool& out) {
  if (text == "true" || text == "1" || text == "on" || text == "yes") return out = true, true;
  if (text == "false" || text == "0" || text == "off" || text == "no") return out = false, true;
  return false;
}

template <typename T>
std::string to_text(T value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

template <typename T>
Field number(std::string name, T TrackerConfig::*member) {
  return {std::move(name), [member](const TrackerConfig& c) { return to_text(c.*member); },
          [member](TrackerConfig& c, const std::string& v) { return parse_number(v, c.*member); }};
}

template <typename T>
Field grid_number(std::string name, T GridGeometry::*member) {
  return {std::move(name), [member](const TrackerConfig& c) { return to_text(c.grid.*member); },
          [member](TrackerConfig& c, const std::string& v) { return parse_number(v, c.grid.*member); }};
}

Field flag(std::string name, bool TrackerConfig::*member) {
  return {std::move(name), [member](const TrackerConfig& c) { return std::string(c.*member ? "true" : "false"); },
          [member](TrackerConfig& c, const std::string& v) { return parse_bool(v, c.*member); }};
}

const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      grid_number("grid.rows", &GridGeometry::rows),
      grid_number("grid.cols", &GridGeometry::cols),
      grid_number("grid.cell_size_m", &GridGeometry::cell_size_m),
      grid_number("grid.z_min_m", &GridGeometry::z_min_m),
      grid_number("grid.x_min_m", &GridGeometry::x_min_m),
      number("particles_per_cell", &TrackerConfig::particles_per_cell),
      number("position_diffusion_m_per_sqrt_s", &TrackerConfig::position_diffusion_m_per_sqrt_s),
      number("velocity_diffusion_mps_per_sqrt_s", &TrackerConfig::velocity_diffusion_mps_per_sqrt_s),
      number("baseline_m", &TrackerConfig::baseline_m),
      number("focal_px", &TrackerConfig::focal_px),
      number("disparity_sigma_px", &TrackerConfig::disparity_sigma_px),
      number("camera_x_m", &TrackerConfig::camera_x_m),
      number("min_window_half_rows", &TrackerConfig::min_window_half_rows),
      number("min_window_half_cols", &TrackerConfig::min_window_half_cols),
      number("likelihood_floor", &TrackerConfig::likelihood_floor),
      flag("use_visibility", &TrackerConfig::use_visibility),
      number("occlusion_bin_deg", &TrackerConfig::occlusion_bin_deg),
      number("occlusion_margin_m", &TrackerConfig::occlusion_margin_m),
      number("occlusion_margin_sigmas", &TrackerConfig::occlusion_margin_sigmas),
      flag("use_distance_cue", &TrackerConfig::use_distance_cue),
      number("distance_cue_sigma_scale", &TrackerConfig::distance_cue_sigma_scale),
      flag("use_particle_age", &TrackerConfig::use_particle_age),
      number("min_particle_age", &TrackerConfig::min_particle_age),
      number("init_particles_per_cell", &TrackerConfig::init_particles_per_cell),
      number("init_min_p_occupied", &TrackerConfig::init_min_p_occupied),
      number("init_vx_min_mps", &TrackerConfig::init_vx_min_mps),
      number("init_vx_max_mps", &TrackerConfig::init_vx_max_mps),
      number("init_vz_min_mps", &TrackerConfig::init_vz_min_mps),
      number("init_vz_max_mps", &TrackerConfig::init_vz_max_mps),
      number("occupied_threshold", &TrackerConfig::occupied_threshold),
      number("dynamic_sigma_factor", &TrackerConfig::dynamic_sigma_factor),
      number("min_dynamic_speed_mps", &TrackerConfig::min_dynamic_speed_mps),
      number("min_particles_for_velocity", &TrackerConfig::min_particles_for_velocity),
      number("birth_probability", &TrackerConfig::birth_probability),
      number("birth_speed_max_mps", &TrackerConfig::birth_speed_max_mps),
      number("survival_probability", &TrackerConfig::survival_probability),
      number("dynamic_resolution_s", &TrackerConfig::dynamic_resolution_s),
      number("along_track_diffusion_mps_per_sqrt_s", &TrackerConfig::along_track_diffusion_mps_per_sqrt_s),
      number("seed", &TrackerConfig::seed),
  };
  return table;
}

// The third model's departures from the journal version (tracker_config.h), at the values the
// suite measured; seed and journal set them to "off". Medians over seeds 1-5, stereo, journal ->
// this switch alone: dynamic_resolution_s 0.4: urban_mixed dynamic FPR 0.093 -> 0.066 (TPR 0.959 ->
// 0.943); along-track 1.5: follow_leader speed MAE 1.64 -> 1.33 km/h, NEES 6.5 -> 3.9 (pedestrians'
// speed MAE 0.33 -> 0.42); both: FPR 0.048 at TPR 0.942. Off here, measured worse or mixed: births
// p_B 0.1 (FPR 0.039 but TPR 0.79, crossing_135 std up to 11.5 deg, lag 4 -> 9 frames) and
// survival 0.98 (particles -15 %, tracking time -18 %, accuracy unchanged, crossing mean up to 136.8).
struct Departures {
  double birth_probability, birth_speed_max_mps, survival_probability, dynamic_resolution_s,
      along_track_diffusion_mps_per_sqrt_s;
};
constexpr Departures kNoiseAware{0.0, 20.0, 1.0, 0.4, 1.5};
constexpr Departures kOff{0.0, 20.0, 1.0, 0.0, 0.0};

void set_departures(TrackerConfig& c, const Departures& d) {
  c.birth_probability = d.birth_probability;
  c.birth_speed_max_mps = d.birth_speed_max_mps;
  c.survival_probability = d.survival_probability;
  c.dynamic_resolution_s = d.dynamic_resolution_s;
  c.along_track_diffusion_mps_per_sqrt_s = d.along_track_diffusion_mps_per_sqrt_s;
}
bool has_departures(const TrackerConfig& c, const Departures& d) {
  return c.birth_probability == d.birth_probability && c.birth_speed_max_mps == d.birth_speed_max_mps &&
         c.survival_probability == d.survival_probability && c.dynamic_resolution_s == d.dynamic_resolution_s &&
         c.along_track_diffusion_mps_per_sqrt_s == d.along_track_diffusion_mps_per_sqrt_s;
}

std::string model_name(const TrackerConfig& c) {
  const bool journal = c.use_visibility && c.use_distance_cue && c.use_particle_age;
  if (journal && has_departures(c, kOff)) return "journal";
  if (journal && has_departures(c, kNoiseAware)) return "noise_aware";
  if (!c.use_visibility && !c.use_distance_cue && !c.use_particle_age && has_departures(c, kOff)) return "seed";
  return "custom";
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

std::optional<std::string> validate(const TrackerConfig& c) {
  auto fail = [](const std::string& field, const std::string& why) {
    return std::optional<std::string>("tracker." + field + ": " + why);
  };
  if (c.grid.rows <= 0) return fail("grid.rows", "must be positive");
  if (c.grid.cols <= 0) return fail("grid.cols", "must be positive");
  if (!finite_positive(c.grid.cell_size_m)) return fail("grid.cell_size_m", "must be a positive number");
  if (!std::isfinite(c.grid.z_min_m)) return fail("grid.z_min_m", "must be finite");
  if (!std::isfinite(c.grid.x_min_m)) return fail("grid.x_min_m", "must be finite");
  if (c.particles_per_cell <= 0) return fail("particles_per_cell", "N_C must be positive");
  if (c.particles_per_cell > 65535) return fail("particles_per_cell", "N_C must be at most 65535");
  if (!finite_non_negative(c.position_diffusion_m_per_sqrt_s))
    return fail("position_diffusion_m_per_sqrt_s", "must be a non-negative number");
  if (!finite_non_negative(c.velocity_diffusion_mps_per_sqrt_s))
    return fail("velocity_diffusion_mps_per_sqrt_s", "must be a non-negative number");
  if (!finite_positive(c.baseline_m)) return fail("baseline_m", "must be a positive number");
  if (!finite_positive(c.focal_px)) return fail("focal_px", "must be a positive number");
  if (!finite_non_negative(c.disparity_sigma_px)) return fail("disparity_sigma_px", "must be a non-negative number");
  if (!std::isfinite(c.camera_x_m)) return fail("camera_x_m", "must be finite");
  if (c.min_window_half_rows < 0) return fail("min_window_half_rows", "must not be negative");
  if (c.min_window_half_cols < 0) return fail("min_window_half_cols", "must not be negative");
  if (!(c.likelihood_floor >= 0.0 && c.likelihood_floor < 0.5)) return fail("likelihood_floor", "must be in [0, 0.5)");
  if (!(c.occlusion_bin_deg > 0.0 && c.occlusion_bin_deg <= 10.0)) return fail("occlusion_bin_deg", "must be in (0, 10]");
  if (!finite_non_negative(c.occlusion_margin_m)) return fail("occlusion_margin_m", "must be a non-negative number");
  if (!finite_non_negative(c.occlusion_margin_sigmas)) return fail("occlusion_margin_sigmas", "must be a non-negative number");
  if (!finite_positive(c.distance_cue_sigma_scale)) return fail("distance_cue_sigma_scale", "must be a positive number");
  if (c.min_particle_age < 0) return fail("min_particle_age", "must not be negative");
  if (c.init_particles_per_cell <= 0 || c.init_particles_per_cell > c.particles_per_cell)
    return fail("init_particles_per_cell", "must be in [1, particles_per_cell]");
  if (!(c.init_min_p_occupied >= 0.0 && c.init_min_p_occupied <= 1.0)) return fail("init_min_p_occupied", "must be in [0, 1]");
  if (!std::isfinite(c.init_vx_min_mps) || !std::isfinite(c.init_vx_max_mps) || c.init_vx_min_mps > c.init_vx_max_mps)
    return fail("init_vx_min_mps", "must be finite and not above init_vx_max_mps");
  if (!std::isfinite(c.init_vz_min_mps) || !std::isfinite(c.init_vz_max_mps) || c.init_vz_min_mps > c.init_vz_max_mps)
    return fail("init_vz_min_mps", "must be finite and not above init_vz_max_mps");
  if (!(c.occupied_threshold >= 0.0 && c.occupied_threshold <= 1.0)) return fail("occupied_threshold", "must be in [0, 1]");
  if (!finite_non_negative(c.dynamic_sigma_factor)) return fail("dynamic_sigma_factor", "must be a non-negative number");
  if (!finite_non_negative(c.min_dynamic_speed_mps)) return fail("min_dynamic_speed_mps", "must be a non-negative number");
  if (c.min_particles_for_velocity < 1) return fail("min_particles_for_velocity", "must be at least 1");
  if (!(c.birth_probability >= 0.0 && c.birth_probability < 1.0)) return fail("birth_probability", "must be in [0, 1)");
  if (!finite_non_negative(c.birth_speed_max_mps)) return fail("birth_speed_max_mps", "must be a non-negative number");
  if (!(c.survival_probability > 0.0 && c.survival_probability <= 1.0)) return fail("survival_probability", "must be in (0, 1]");
  if (!finite_non_negative(c.dynamic_resolution_s)) return fail("dynamic_resolution_s", "must be a non-negative number");
  if (!finite_non_negative(c.along_track_diffusion_mps_per_sqrt_s))
    return fail("along_track_diffusion_mps_per_sqrt_s", "must be a non-negative number");
  return std::nullopt;
}

std::optional<std::string> set_parameter(TrackerConfig& config, const std::string& key, const std::string& value) {
  if (key == "model") {
    if (value != "seed" && value != "journal" && value != "noise_aware")
      return "tracker.model: expected seed, journal or dogm, got '" + value + "'";
    config.use_visibility = config.use_distance_cue = config.use_particle_age = value != "seed";
    set_departures(config, value == "noise_aware" ? kNoiseAware : kOff);
    return std::nullopt;
  }
  for (const auto& field : fields()) {
    if (field.name != key) continue;
    TrackerConfig candidate = config;
    if (!field.set(candidate, value)) return "tracker." + key + ": cannot read '" + value + "'";
    config = candidate;
    return std::nullopt;
  }
  return "tracker." + key + ": unknown tracker parameter";
}

std::vector<std::pair<std::string, std::string>> list_parameters(const TrackerConfig& config) {
  std::vector<std::pair<std::string, std::string>> out;
  out.emplace_back("model", model_name(config));
  for (const auto& field : fields()) out.emplace_back(field.name, field.get(config));
  return out;
}

}  // namespace pgt::grid
