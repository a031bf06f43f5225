#include "tracker/reconstruction/reconstruction_config.h"

#include <charconv>
#include <cmath>
#include <variant>

namespace pgt::recon {
namespace {

using FieldPointer = std::variant<float ReconstructionConfig::*, int ReconstructionConfig::*,
                                  bool ReconstructionConfig::*>;

struct Field {
  std::string_view name;
  FieldPointer pointer;
};

// The one list of settable fields: apply_setting and its error messages read it.
constexpr Field kFields[] = {
    {"min_height_m", &ReconstructionConfig::min_height_m},
    {"max_height_m", &ReconstructionConfig::max_height_m},
    {"static_speed_mps", &ReconstructionConfig::static_speed_mps},
    {"require_dynamic_flag", &ReconstructionConfig::require_dynamic_flag},
    {"polar_angle_step_deg", &ReconstructionConfig::polar_angle_step_deg},
    {"polar_half_fov_deg", &ReconstructionConfig::polar_half_fov_deg},
    {"polar_min_range_m", &ReconstructionConfig::polar_min_range_m},
    {"polar_max_range_m", &ReconstructionConfig::polar_max_range_m},
    {"polar_range_cell_fraction", &ReconstructionConfig::polar_range_cell_fraction},
    {"min_points_per_cell", &ReconstructionConfig::min_points_per_cell},
    {"histogram_bin_deg", &ReconstructionConfig::histogram_bin_deg},
    {"cell_moving_fraction", &ReconstructionConfig::cell_moving_fraction},
    {"use_motion", &ReconstructionConfig::use_motion},
    {"neighbour_reach_cells", &ReconstructionConfig::neighbour_reach_cells},
    {"max_depth_gap_m", &ReconstructionConfig::max_depth_gap_m},
    {"max_depth_gap_fraction", &ReconstructionConfig::max_depth_gap_fraction},
    {"max_orientation_difference_deg", &ReconstructionConfig::max_orientation_difference_deg},
    {"max_speed_difference_fraction", &ReconstructionConfig::max_speed_difference_fraction},
    {"join_unknown_with_moving", &ReconstructionConfig::join_unknown_with_moving},
    {"join_static_with_moving", &ReconstructionConfig::join_static_with_moving},
    {"min_object_points", &ReconstructionConfig::min_object_points},
    {"min_motion_peak_points", &ReconstructionConfig::min_motion_peak_points},
    {"min_motion_peak_fraction", &ReconstructionConfig::min_motion_peak_fraction},
    {"min_moving_point_fraction", &ReconstructionConfig::min_moving_point_fraction},
};

constexpr std::string_view kPrefix = "reconstruction.";

std::string bad(std::string_view field, std::string_view why) {
  return std::string(kPrefix) + std::string(field) + ": " + std::string(why);
}

bool is_fraction(float v) { return std::isfinite(v) && v >= 0.0f && v <= 1.0f; }

std::optional<float> parse_float(std::string_view text) {
  float value = 0.0f;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<int> parse_int(std::string_view text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::optional<bool> parse_bool(std::string_view text) {
  if (text == "true" || text == "1" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "0" || text == "no" || text == "off") return false;
  return std::nullopt;
}

}  // namespace

std::optional<std::string> validate(const ReconstructionConfig& c) {
  if (!std::isfinite(c.min_height_m)) return bad("min_height_m", "must be finite");
  if (!std::isfinite(c.max_height_m) || c.max_height_m <= c.min_height_m)
    return bad("max_height_m", "must be greater than min_height_m");
  if (!std::isfinite(c.static_speed_mps) || c.static_speed_mps < 0.0f)
    return bad("static_speed_mps", "must be >= 0");
  if (!(c.polar_angle_step_deg > 0.0f && c.polar_angle_step_deg <= 10.0f))
    return bad("polar_angle_step_deg", "must be in (0, 10]");
  if (!(c.polar_half_fov_deg > 0.0f && c.polar_half_fov_deg < 90.0f))
    return bad("polar_half_fov_deg", "must be in (0, 90)");
  if (!(c.polar_min_range_m > 0.0f)) return bad("polar_min_range_m", "must be > 0");
  if (!(c.polar_max_range_m > c.polar_min_range_m))
    return bad("polar_max_range_m", "must be greater than polar_min_range_m");
  if (!(c.polar_range_cell_fraction > 0.001f && c.polar_range_cell_fraction <= 1.0f))
    return bad("polar_range_cell_fraction", "must be in (0.001, 1]");
  {
    // The grid's per-cell tables are allocated every frame: keep them to a few million cells.
    const double sectors = std::ceil(2.0 * c.polar_half_fov_deg / c.polar_angle_step_deg);
    const double rings = std::ceil(std::log(c.polar_max_range_m / c.polar_min_range_m) /
                                   std::log1p(static_cast<double>(c.polar_range_cell_fraction)));
    if (sectors * rings > 4.0e6)
      return bad("polar_range_cell_fraction", "with polar_angle_step_deg gives more than 4 million polar cells");
  }
  if (c.min_points_per_cell < 1) return bad("min_points_per_cell", "must be >= 1");
  if (!(c.histogram_bin_deg >= 0.5f && c.histogram_bin_deg <= 90.0f))
    return bad("histogram_bin_deg", "must be in [0.5, 90]");
  {
    const float bins = 360.0f / c.histogram_bin_deg;
    if (std::fabs(bins - std::round(bins)) > 1e-3f) return bad("histogram_bin_deg", "must divide 360");
  }
  if (!is_fraction(c.cell_moving_fraction)) return bad("cell_moving_fraction", "must be in [0, 1]");
  if (c.neighbour_reach_cells < 1 || c.neighbour_reach_cells > 10)
    return bad("neighbour_reach_cells", "must be in [1, 10]");
  if (!std::isfinite(c.max_depth_gap_m) || c.max_depth_gap_m < 0.0f) return bad("max_depth_gap_m", "must be >= 0");
  if (!std::isfinite(c.max_depth_gap_fraction) || c.max_depth_gap_fraction < 0.0f)
    return bad("max_depth_gap_fraction", "must be >= 0");
  if (!(c.max_orientation_difference_deg > 0.0f && c.max_orientation_difference_deg <= 180.0f))
    return bad("max_orientation_difference_deg", "must be in (0, 180]");
  if (!(c.max_speed_difference_fraction > 0.0f && c.max_speed_difference_fraction <= 1.0f))
    return bad("max_speed_difference_fraction", "must be in (0, 1]");
  if (c.min_object_points < 1) return bad("min_object_points", "must be >= 1");
  if (c.min_motion_peak_points < 1) return bad("min_motion_peak_points", "must be >= 1");
  if (!is_fraction(c.min_motion_peak_fraction)) return bad("min_motion_peak_fraction", "must be in [0, 1]");
  if (!is_fraction(c.min_moving_point_fraction)) return bad("min_moving_point_fraction", "must be in [0, 1]");
  return std::nullopt;
}

std::optional<std::string> apply_setting(ReconstructionConfig& config, std::string_view key,
                                         std::string_view value) {
  if (key.substr(0, kPrefix.size()) != kPrefix)
    return std::string(key) + ": not a reconstruction key (expected reconstruction.<field>)";
  const std::string_view name = key.substr(kPrefix.size());
  for (const Field& field : kFields) {
    if (field.name != name) continue;
    ReconstructionConfig candidate = config;
    std::optional<std::string> error;
    std::visit(
        [&](auto pointer) {
          using T = std::remove_reference_t<decltype(candidate.*pointer)>;
          if constexpr (std::is_same_v<T, float>) {
            const auto v = parse_float(value);
            if (v) candidate.*pointer = *v; else error = bad(name, "'" + std::string(value) + "' is not a number");
          } else if constexpr (std::is_same_v<T, int>) {
            const auto v = parse_int(value);
            if (v) candidate.*pointer = *v; else error = bad(name, "'" + std::string(value) + "' is not an integer");
          } else {
            const auto v = parse_bool(value);
            if (v) candidate.*pointer = *v; else error = bad(name, "'" + std::string(value) + "' is not true/false");
          }
        },
        field.pointer);
    if (error) return error;
    if (auto invalid = validate(candidate)) return invalid;
    config = candidate;
    return std::nullopt;
  }
  return std::string(key) + ": unknown key";
}

}  // namespace pgt::recon
