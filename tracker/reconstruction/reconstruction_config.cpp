#include "tracker/reconstruction/reconstruction_config.h"

#include <cmath>

namespace pgt::recon {

using params::flag;
using params::number;

const params::ParameterTable<ReconstructionConfig>& reconstruction_parameters() {
  using C = ReconstructionConfig;
  static const params::ParameterTable<C> table({
      number("reconstruction.min_height_m", &C::min_height_m, "(-inf, inf)", "m", "points lower than this above the road are road points"),
      number("reconstruction.max_height_m", &C::max_height_m, "(-inf, inf)", "m",
             "points higher are overhanging structures; above min_height_m"),
      number("reconstruction.static_speed_mps", &C::static_speed_mps, "[0, inf)", "m/s", "a cell slower than this is static"),
      flag("reconstruction.require_dynamic_flag", &C::require_dynamic_flag,
           "a moving cell must also carry the tracker's 2-sigma dynamic flag"),
      number("reconstruction.polar_angle_step_deg", &C::polar_angle_step_deg, "(0, 10]", "deg", "angular width of a polar cell"),
      number("reconstruction.polar_half_fov_deg", &C::polar_half_fov_deg, "(0, 90)", "deg",
             "sectors cover azimuth atan2(x, z) in [-this, +this]"),
      number("reconstruction.polar_min_range_m", &C::polar_min_range_m, "(0, inf)", "m", "nearer points are ignored"),
      number("reconstruction.polar_max_range_m", &C::polar_max_range_m, "(-inf, inf)", "m",
             "farther points are ignored; above polar_min_range_m"),
      number("reconstruction.polar_range_cell_fraction", &C::polar_range_cell_fraction, "(0.001, 1]", "-",
             "radial depth of a polar cell over its inner range"),
      number("reconstruction.min_points_per_cell", &C::min_points_per_cell, "[1, inf)", "points", "sparser polar cells are not labelled"),
      number("reconstruction.histogram_bin_deg", &C::histogram_bin_deg, "[0.5, 90]", "deg",
             "orientation histogram bin (eq. 20-21); must divide 360"),
      number("reconstruction.cell_moving_fraction", &C::cell_moving_fraction, "[0, 1]", "-",
             "a polar cell moves when this share of its points move"),
      flag("reconstruction.use_motion", &C::use_motion, "label by vicinity and motion (Fig. 14); false: vicinity alone (Fig. 13)"),
      number("reconstruction.neighbour_reach_cells", &C::neighbour_reach_cells, "[1, 10]", "cells",
             "neighbours within this grid distance in angle and range"),
      number("reconstruction.max_depth_gap_m", &C::max_depth_gap_m, "[0, inf)", "m", "depth coherency: absolute gap allowed ..."),
      number("reconstruction.max_depth_gap_fraction", &C::max_depth_gap_fraction, "[0, inf)", "-", "... or this share of the range"),
      number("reconstruction.max_orientation_difference_deg", &C::max_orientation_difference_deg, "(0, 180]", "deg",
             "two moving cells join when their orientations differ by less"),
      number("reconstruction.max_speed_difference_fraction", &C::max_speed_difference_fraction, "(0, 1]", "-",
             "... and their speeds by less than this share of the larger"),
      flag("reconstruction.join_unknown_with_moving", &C::join_unknown_with_moving,
           "a cell without velocity may join a moving one"),
      flag("reconstruction.join_static_with_moving", &C::join_static_with_moving,
           "a measured static cell may join a moving one"),
      number("reconstruction.min_object_points", &C::min_object_points, "[1, inf)", "points", "smaller groups are clutter"),
      number("reconstruction.min_motion_peak_points", &C::min_motion_peak_points, "[1, inf)", "points",
             "votes the largest orientation peak needs (eq. 21) ..."),
      number("reconstruction.min_motion_peak_fraction", &C::min_motion_peak_fraction, "[0, 1]", "-",
             "... and this share of all motion votes"),
      number("reconstruction.min_moving_point_fraction", &C::min_moving_point_fraction, "[0, 1]", "-",
             "... and this share of the object's points must move"),
  });
  return table;
}

std::optional<params::ParameterError> validate(const ReconstructionConfig& c) {
  if (auto error = reconstruction_parameters().check(c)) return error;
  auto bad = [](const char* field, const char* why) {
    return params::ParameterError{std::string("reconstruction.") + field, why};
  };
  if (c.max_height_m <= c.min_height_m) return bad("max_height_m", "must be greater than min_height_m");
  if (!(c.polar_max_range_m > c.polar_min_range_m)) return bad("polar_max_range_m", "must be greater than polar_min_range_m");
  {
    // The grid's per-cell tables are allocated every frame: keep them to a few million cells.
    const double sectors = std::ceil(2.0 * c.polar_half_fov_deg / c.polar_angle_step_deg);
    const double rings = std::ceil(std::log(c.polar_max_range_m / c.polar_min_range_m) /
                                   std::log1p(static_cast<double>(c.polar_range_cell_fraction)));
    if (sectors * rings > 4.0e6)
      return bad("polar_range_cell_fraction", "with polar_angle_step_deg gives more than 4 million polar cells");
  }
  {
    const float bins = 360.0f / c.histogram_bin_deg;
    if (std::fabs(bins - std::round(bins)) > 1e-3f) return bad("histogram_bin_deg", "must divide 360");
  }
  return std::nullopt;
}

}  // namespace pgt::recon
