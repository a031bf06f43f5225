#include "tracker/stereo/stereo_config.h"

namespace pgt::stereo {

using params::number;
using params::ParameterError;

const params::ParameterTable<StereoConfig>& stereo_parameters() {
  using C = StereoConfig;
  static const params::ParameterTable<C> table({
      params::choice<C, Sensor>("stereo.sensor", &C::sensor, {{"stereo", Sensor::kStereo}, {"ideal", Sensor::kIdeal}},
                                "stereo: SGBM on the rendered pair; ideal: the rendered depth (plus ideal_sigma_d_px)"),
      params::choice<C, SgbmMode>("stereo.sgbm_mode", &C::sgbm_mode,
                                  {{"sgbm", SgbmMode::kSgbm}, {"hh", SgbmMode::kHh}, {"3way", SgbmMode::kSgbm3Way},
                                   {"hh4", SgbmMode::kHh4}},
                                  "cv::StereoSGBM::MODE_*"),
      number("stereo.min_disparity_px", &C::min_disparity_px, "[0, inf)", "px", "smallest disparity searched"),
      number("stereo.num_disparities", &C::num_disparities, "(0, inf)", "px", "search range, a multiple of 16"),
      number("stereo.block_size_px", &C::block_size_px, "[1, 51]", "px", "matching window side, odd"),
      number("stereo.p1_penalty", &C::p1_penalty, "[0, inf)", "cost", "SGM penalty for |dd| = 1; 0: 8 * block_size^2"),
      number("stereo.p2_penalty", &C::p2_penalty, "[0, inf)", "cost",
             "SGM penalty for |dd| > 1, above P1; 0: 32 * block_size^2"),
      number("stereo.disp12_max_diff_px", &C::disp12_max_diff_px, "[-inf, inf]", "px",
             "left-right check tolerance; negative disables it"),
      number("stereo.pre_filter_cap", &C::pre_filter_cap, "[1, 63]", "grey", "clip of the x-derivative prefilter"),
      number("stereo.uniqueness_ratio_pct", &C::uniqueness_ratio_pct, "[0, 100]", "%", "margin the best cost must win by"),
      number("stereo.speckle_window_px", &C::speckle_window_px, "[0, inf)", "px", "largest speckle removed; 0: no filter"),
      number("stereo.speckle_range_px", &C::speckle_range_px, "[0, inf)", "px", "disparity variation inside one speckle"),
      number("stereo.min_texture_grey", &C::min_texture_grey, "[0, inf)", "grey/px",
             "pixels whose mean |dI/du| over texture_window_px is below this get no disparity; 0: off"),
      number("stereo.texture_window_px", &C::texture_window_px, "[1, inf)", "px", "side of the texture check's square, odd"),
      number("stereo.discontinuity_radius_px", &C::discontinuity_radius_px, "[0, 50]", "px",
             "half side of the square of the depth-discontinuity filter; 0: off"),
      number("stereo.discontinuity_max_step_px", &C::discontinuity_max_step_px, "[0, 1024]", "px",
             "disparity span inside that square above which a pixel is dropped"),
      number("stereo.subpixel_window_px", &C::subpixel_window_px, "[0, 101]", "px",
             "row window of the Lucas-Kanade sub-pixel refinement, odd; 0: SGBM's own"),
      number("stereo.ideal_sigma_d_px", &C::ideal_sigma_d_px, "[0, inf)", "px", "Gaussian disparity noise of the ideal sensor"),
      number("stereo.road_min_z_m", &C::road_min_z_m, "[0, inf)", "m", "near edge of the road-fit region"),
      number("stereo.road_max_z_m", &C::road_max_z_m, "(-inf, inf)", "m", "far edge of the road-fit region, above road_min_z_m"),
      number("stereo.road_max_abs_x_m", &C::road_max_abs_x_m, "(0, inf)", "m", "lateral half width of the road-fit region"),
      number("stereo.road_prior_band_m", &C::road_prior_band_m, "(0, inf)", "m", "only points within +-this of y = 0 may be road"),
      number("stereo.road_inlier_threshold_m", &C::road_inlier_threshold_m, "(0, inf)", "m", "point-to-plane distance of an inlier"),
      number("stereo.road_ransac_iterations", &C::road_ransac_iterations, "[1, inf)", "iterations", "RANSAC hypotheses per frame"),
      number("stereo.road_ransac_sample_points", &C::road_ransac_sample_points, "[3, inf)", "points",
             "candidates subsampled for hypothesis scoring"),
      number("stereo.road_ransac_seed", &C::road_ransac_seed, "[0, inf)", "-",
             "seed of the road fit (fixed per frame); the run derives it from --seed"),
      number("stereo.road_max_tilt_deg", &C::road_max_tilt_deg, "(0, 90)", "deg", "road normals tilted more are rejected"),
      number("stereo.road_min_inliers", &C::road_min_inliers, "[3, inf)", "points", "fewer: keep the nominal road y = 0"),
      number("stereo.min_obstacle_height_m", &C::min_obstacle_height_m, "[0, inf)", "m",
             "points this far above the fitted road or more are obstacle points ..."),
      number("stereo.max_obstacle_height_m", &C::max_obstacle_height_m, "(-inf, inf)", "m",
             "... and at most this high (above min_obstacle_height_m)"),
      number("stereo.min_points_per_cell", &C::min_points_per_cell, "[1, inf)", "points", "absolute floor of obstacle points in a cell"),
      number("stereo.min_density_ratio", &C::min_density_ratio, "[0, inf)", "-",
             "obstacle cell: count >= this * the count of a vertical surface density_reference_height_m tall"),
      number("stereo.density_reference_height_m", &C::density_reference_height_m, "(0, inf)", "m",
             "height of that reference surface"),
      number("stereo.density_sigma_d_px", &C::density_sigma_d_px, "[0, inf)", "px", "sigma_d (eq. 15) spreading a surface over rows"),
  });
  return table;
}

const params::ParameterTable<StereoCamera>& camera_parameters() {
  using C = StereoCamera;
  static const params::ParameterTable<C> table({
      // 8192: the renderer's frame buffers and SGBM's cost volume must fit (16384 fails inside GL).
      number("camera.width", &C::width, "[16, 8192]", "px", "image width"),
      number("camera.height", &C::height, "[16, 8192]", "px", "image height"),
      number("camera.focal_px", &C::focal_px, "(0, inf)", "px", "focal length f (square pixels)"),
      params::optional_number("camera.cx", &C::cx, "[0, inf)", "px", "principal point column, inside the image; auto: (width - 1) / 2"),
      params::optional_number("camera.cy", &C::cy, "[0, inf)", "px", "principal point row, inside the image; auto: (height - 1) / 2"),
      number("camera.baseline_m", &C::baseline_m, "(0, inf)", "m", "stereo baseline b, right camera to the right"),
      number("camera.height_m", &C::height_m, "(0, inf)", "m", "left camera centre above the road"),
      number("camera.pitch_deg", &C::pitch_deg, "(-45, 45)", "deg", "positive tilts the optical axes down"),
      number("camera.max_range_m", &C::max_range_m, "(0, inf)", "m", "depth beyond which points are dropped and cells unseen"),
  });
  return table;
}

std::optional<params::ParameterError> validate(const StereoConfig& c) {
  if (auto error = stereo_parameters().check(c)) return error;
  auto fail = [](const char* field, const std::string& rule) {
    return ParameterError{std::string("stereo.") + field, rule};
  };
  if (c.num_disparities % 16 != 0) return fail("num_disparities", "must be a positive multiple of 16");
  if (c.block_size_px % 2 == 0) return fail("block_size_px", "must be odd, in [1, 51]");
  const int p1 = c.p1_penalty ? c.p1_penalty : 8 * c.block_size_px * c.block_size_px;
  const int p2 = c.p2_penalty ? c.p2_penalty : 32 * c.block_size_px * c.block_size_px;
  if (p2 <= p1) return fail("p2_penalty", "must exceed p1_penalty (SGM needs P2 > P1)");
  if (c.texture_window_px % 2 == 0) return fail("texture_window_px", "must be odd and >= 1");
  if (c.subpixel_window_px > 0 && c.subpixel_window_px % 2 == 0)
    return fail("subpixel_window_px", "must be 0 or odd in [1, 101]");
  if (!(c.road_max_z_m > c.road_min_z_m)) return fail("road_max_z_m", "must exceed road_min_z_m");
  if (!(c.max_obstacle_height_m > c.min_obstacle_height_m))
    return fail("max_obstacle_height_m", "must exceed min_obstacle_height_m");
  return std::nullopt;
}

std::optional<params::ParameterError> validate(const StereoCamera& c) {
  if (auto error = camera_parameters().check(c)) return error;
  if (c.cx && !(*c.cx <= c.width - 1)) return ParameterError{"camera.cx", "must lie inside the image"};
  if (c.cy && !(*c.cy <= c.height - 1)) return ParameterError{"camera.cy", "must lie inside the image"};
  return std::nullopt;
}

void require_valid(const StereoCamera& camera, const StereoConfig& config) {
  if (auto error = validate(camera)) throw StereoError("invalid stereo camera: " + error->text());
  if (auto error = validate(config)) throw StereoError("invalid stereo config: " + error->text());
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
