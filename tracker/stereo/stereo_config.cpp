#include "tracker/stereo/stereo_config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <utility>

namespace pgt::stereo {
namespace {

double parse_double(const std::string& key, const std::string& value) {
  const char* begin = value.c_str();
  char* end = nullptr;
  errno = 0;
  const double parsed = std::strtod(begin, &end);
  if (value.empty() || end != begin + value.size() || errno == ERANGE || !std::isfinite(parsed)) {
    throw StereoError("stereo setting " + key + ": '" + value + "' is not a finite number");
  }
  return parsed;
}

int parse_int(const std::string& key, const std::string& value) {
  const char* begin = value.c_str();
  char* end = nullptr;
  errno = 0;
  const long parsed = std::strtol(begin, &end, 10);
  if (value.empty() || end != begin + value.size() || errno == ERANGE || parsed < -2147483647L ||
      parsed > 2147483647L) {
    throw StereoError("stereo setting " + key + ": '" + value + "' is not an integer");
  }
  return static_cast<int>(parsed);
}

Sensor parse_sensor(const std::string& key, const std::string& value) {
  if (value == "stereo") return Sensor::kStereo;
  if (value == "ideal") return Sensor::kIdeal;
  throw StereoError("stereo setting " + key + ": '" + value + "' is not one of stereo|ideal");
}

SgbmMode parse_mode(const std::string& key, const std::string& value) {
  if (value == "sgbm") return SgbmMode::kSgbm;
  if (value == "hh") return SgbmMode::kHh;
  if (value == "3way") return SgbmMode::kSgbm3Way;
  if (value == "hh4") return SgbmMode::kHh4;
  throw StereoError("stereo setting " + key + ": '" + value + "' is not one of sgbm|hh|3way|hh4");
}

template <class Config>
using Setter = std::function<void(Config&, const std::string& key, const std::string& value)>;

template <class Config, class T>
Setter<Config> number(T Config::*member) {
  return [member](Config& c, const std::string& key, const std::string& value) {
    if constexpr (std::is_same_v<T, int>) {
      c.*member = parse_int(key, value);
    } else {
      c.*member = parse_double(key, value);
    }
  };
}

// One table of fields: names are the paper's and the config's, so `--set` keys read like code.
const std::vector<std::pair<std::string, Setter<StereoConfig>>>& config_fields() {
  using C = StereoConfig;
  static const std::vector<std::pair<std::string, Setter<C>>> fields = {
      {"sensor", [](C& c, const std::string& k, const std::string& v) { c.sensor = parse_sensor(k, v); }},
      {"sgbm_mode", [](C& c, const std::string& k, const std::string& v) { c.sgbm_mode = parse_mode(k, v); }},
      {"min_disparity_px", number(&C::min_disparity_px)},
      {"num_disparities", number(&C::num_disparities)},
      {"block_size_px", number(&C::block_size_px)},
      {"p1_penalty", number(&C::p1_penalty)},
      {"p2_penalty", number(&C::p2_penalty)},
      {"disp12_max_diff_px", number(&C::disp12_max_diff_px)},
      {"pre_filter_cap", number(&C::pre_filter_cap)},
      {"uniqueness_ratio_pct", number(&C::uniqueness_ratio_pct)},
      {"speckle_window_px", number(&C::speckle_window_px)},
      {"speckle_range_px", number(&C::speckle_range_px)},
      {"min_texture_grey", number(&C::min_texture_grey)},
      {"texture_window_px", number(&C::texture_window_px)},
      {"discontinuity_radius_px", number(&C::discontinuity_radius_px)},
      {"discontinuity_max_step_px", number(&C::discontinuity_max_step_px)},
      {"subpixel_window_px", number(&C::subpixel_window_px)},
      {"ideal_sigma_d_px", number(&C::ideal_sigma_d_px)},
      {"road_min_z_m", number(&C::road_min_z_m)},
      {"road_max_z_m", number(&C::road_max_z_m)},
      {"road_max_abs_x_m", number(&C::road_max_abs_x_m)},
      {"road_prior_band_m", number(&C::road_prior_band_m)},
      {"road_inlier_threshold_m", number(&C::road_inlier_threshold_m)},
      {"road_ransac_iterations", number(&C::road_ransac_iterations)},
      {"road_ransac_sample_points", number(&C::road_ransac_sample_points)},
      {"road_ransac_seed", number(&C::road_ransac_seed)},
      {"road_max_tilt_deg", number(&C::road_max_tilt_deg)},
      {"road_min_inliers", number(&C::road_min_inliers)},
      {"min_obstacle_height_m", number(&C::min_obstacle_height_m)},
      {"max_obstacle_height_m", number(&C::max_obstacle_height_m)},
      {"min_points_per_cell", number(&C::min_points_per_cell)},
      {"min_density_ratio", number(&C::min_density_ratio)},
      {"density_reference_height_m", number(&C::density_reference_height_m)},
      {"density_sigma_d_px", number(&C::density_sigma_d_px)},
  };
  return fields;
}

const std::vector<std::pair<std::string, Setter<StereoCamera>>>& camera_fields() {
  using C = StereoCamera;
  static const std::vector<std::pair<std::string, Setter<C>>> fields = {
      {"width", number(&C::width)},
      {"height", number(&C::height)},
      {"focal_px", number(&C::focal_px)},
      {"cx", [](C& c, const std::string& k, const std::string& v) { c.cx = parse_double(k, v); }},
      {"cy", [](C& c, const std::string& k, const std::string& v) { c.cy = parse_double(k, v); }},
      {"baseline_m", number(&C::baseline_m)},
      {"height_m", number(&C::height_m)},
      {"pitch_deg", number(&C::pitch_deg)},
      {"max_range_m", number(&C::max_range_m)},
  };
  return fields;
}

template <class Config, class Fields>
void apply(Config& config, const Fields& fields, const std::string& prefix, const std::string& key,
           const std::string& value) {
  if (key.rfind(prefix, 0) != 0) {
    throw StereoError("unknown setting '" + key + "': expected " + prefix + "<field>");
  }
  const std::string field = key.substr(prefix.size());
  for (const auto& [name, set] : fields) {
    if (name != field) continue;
    Config candidate = config;
    set(candidate, key, value);
    if (auto error = validation_error(candidate)) {
      throw StereoError("setting " + key + "=" + value + " rejected: " + *error);
    }
    config = candidate;
    return;
  }
  throw StereoError("unknown setting '" + key + "'");
}

}  // namespace

std::optional<std::string> validation_error(const StereoConfig& c) {
  auto fail = [&](const char* field, const std::string& rule) -> std::optional<std::string> {
    return std::string("stereo.") + field + " " + rule;
  };
  if (c.min_disparity_px < 0) return fail("min_disparity_px", "must be >= 0");
  if (c.num_disparities <= 0 || c.num_disparities % 16 != 0) {
    return fail("num_disparities", "must be a positive multiple of 16");
  }
  if (c.block_size_px < 1 || c.block_size_px % 2 == 0 || c.block_size_px > 51) {
    return fail("block_size_px", "must be odd, in [1, 51]");
  }
  if (c.p1_penalty < 0) return fail("p1_penalty", "must be >= 0 (0 picks 8 * block_size^2)");
  if (c.p2_penalty < 0) return fail("p2_penalty", "must be >= 0 (0 picks 32 * block_size^2)");
  const int p1 = c.p1_penalty ? c.p1_penalty : 8 * c.block_size_px * c.block_size_px;
  const int p2 = c.p2_penalty ? c.p2_penalty : 32 * c.block_size_px * c.block_size_px;
  if (p2 <= p1) return fail("p2_penalty", "must exceed p1_penalty (SGM needs P2 > P1)");
  if (c.pre_filter_cap < 1 || c.pre_filter_cap > 63) return fail("pre_filter_cap", "must be in [1, 63]");
  if (c.uniqueness_ratio_pct < 0 || c.uniqueness_ratio_pct > 100) {
    return fail("uniqueness_ratio_pct", "must be in [0, 100]");
  }
  if (c.speckle_window_px < 0) return fail("speckle_window_px", "must be >= 0");
  if (c.speckle_range_px < 0) return fail("speckle_range_px", "must be >= 0");
  if (!(c.min_texture_grey >= 0.0)) return fail("min_texture_grey", "must be >= 0");
  if (c.texture_window_px < 1 || c.texture_window_px % 2 == 0) return fail("texture_window_px", "must be odd and >= 1");
  if (c.discontinuity_radius_px < 0 || c.discontinuity_radius_px > 50) {
    return fail("discontinuity_radius_px", "must be in [0, 50]");
  }
  if (!(c.discontinuity_max_step_px >= 0.0 && c.discontinuity_max_step_px <= 1024.0)) {
    return fail("discontinuity_max_step_px", "must be in [0, 1024]");
  }
  if (c.subpixel_window_px < 0 || c.subpixel_window_px > 101 || (c.subpixel_window_px > 0 && c.subpixel_window_px % 2 == 0)) {
    return fail("subpixel_window_px", "must be 0 or odd in [1, 101]");
  }
  if (!(c.ideal_sigma_d_px >= 0.0)) return fail("ideal_sigma_d_px", "must be >= 0");
  if (!(c.road_min_z_m >= 0.0)) return fail("road_min_z_m", "must be >= 0");
  if (!(c.road_max_z_m > c.road_min_z_m)) return fail("road_max_z_m", "must exceed road_min_z_m");
  if (!(c.road_max_abs_x_m > 0.0)) return fail("road_max_abs_x_m", "must be > 0");
  if (!(c.road_prior_band_m > 0.0)) return fail("road_prior_band_m", "must be > 0");
  if (!(c.road_inlier_threshold_m > 0.0)) return fail("road_inlier_threshold_m", "must be > 0");
  if (c.road_ransac_iterations < 1) return fail("road_ransac_iterations", "must be >= 1");
  if (c.road_ransac_sample_points < 3) return fail("road_ransac_sample_points", "must be >= 3");
  if (c.road_ransac_seed < 0) return fail("road_ransac_seed", "must be >= 0");
  if (!(c.road_max_tilt_deg > 0.0 && c.road_max_tilt_deg < 90.0)) {
    return fail("road_max_tilt_deg", "must be in (0, 90)");
  }
  if (c.road_min_inliers < 3) return fail("road_min_inliers", "must be >= 3");
  if (!(c.min_obstacle_height_m >= 0.0)) return fail("min_obstacle_height_m", "must be >= 0");
  if (!(c.max_obstacle_height_m > c.min_obstacle_height_m)) {
    return fail("max_obstacle_height_m", "must exceed min_obstacle_height_m");
  }
  if (c.min_points_per_cell < 1) return fail("min_points_per_cell", "must be >= 1");
  if (!(c.min_density_ratio >= 0.0)) return fail("min_density_ratio", "must be >= 0");
  if (!(c.density_reference_height_m > 0.0)) return fail("density_reference_height_m", "must be > 0");
  if (!(c.density_sigma_d_px >= 0.0)) return fail("density_sigma_d_px", "must be >= 0");
  return std::nullopt;
}

std::optional<std::string> validation_error(const StereoCamera& c) {
  auto fail = [](const char* field, const std::string& rule) -> std::optional<std::string> {
    return std::string("camera.") + field + " " + rule;
  };
  if (c.width < 16) return fail("width", "must be >= 16 pixels");
  if (c.height < 16) return fail("height", "must be >= 16 pixels");
  if (!(c.focal_px > 0.0)) return fail("focal_px", "must be > 0");
  if (c.cx && !(*c.cx >= 0.0 && *c.cx <= c.width - 1)) return fail("cx", "must lie inside the image");
  if (c.cy && !(*c.cy >= 0.0 && *c.cy <= c.height - 1)) return fail("cy", "must lie inside the image");
  if (!(c.baseline_m > 0.0)) return fail("baseline_m", "must be > 0");
  if (!(c.height_m > 0.0)) return fail("height_m", "must be > 0 (camera above the road)");
  if (!(std::abs(c.pitch_deg) < 45.0)) return fail("pitch_deg", "must be in (-45, 45)");
  if (!(c.max_range_m > 0.0)) return fail("max_range_m", "must be > 0");
  return std::nullopt;
}

void validate(const StereoConfig& config) {
  if (auto error = validation_error(config)) throw StereoError("invalid stereo config: " + *error);
}

void validate(const StereoCamera& camera) {
  if (auto error = validation_error(camera)) throw StereoError("invalid stereo camera: " + *error);
}

void apply_setting(StereoConfig& config, const std::string& key, const std::string& value) {
  apply(config, config_fields(), "stereo.", key == "sensor" ? std::string("stereo.sensor") : key, value);
}

void apply_setting(StereoCamera& camera, const std::string& key, const std::string& value) {
  apply(camera, camera_fields(), "camera.", key, value);
}

std::vector<std::string> setting_keys() {
  std::vector<std::string> keys{"sensor"};
  for (const auto& field : config_fields()) keys.push_back("stereo." + field.first);
  return keys;
}

std::string to_string(Sensor sensor) { return sensor == Sensor::kIdeal ? "ideal" : "stereo"; }

std::string to_string(SgbmMode mode) {
  switch (mode) {
    case SgbmMode::kSgbm: return "sgbm";
    case SgbmMode::kHh: return "hh";
    case SgbmMode::kSgbm3Way: return "3way";
    case SgbmMode::kHh4: return "hh4";
  }
  return "3way";
}

}  // namespace pgt::stereo
