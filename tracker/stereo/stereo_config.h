#pragma once
// Configuration of the stereo front end (paper section VI and its reference [16]): the camera
// rig, the SGBM matcher, the road fit and the elevation-map thresholds. Plain data with a
// default on every field; each field declared once more, with key, range, unit and doc, in
// stereo_parameters() and camera_parameters() (stereo_config.cpp), which `--set`, the scenario's
// blocks, validation and `pgt params` read; validated on entry.
#include <optional>
#include <stdexcept>
#include <string>

#include "params/parameter_table.h"

namespace pgt::stereo {

// Every error of tracker/stereo: bad configuration, bad images, bad keys. The message names
// the field, key or image that is wrong.
class StereoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A rectified stereo pair with parallel optical axes. Ego frame: x right, y up, z forward,
// origin on the road below the left camera. Camera frame: x right, y down, z optical axis.
// Pixel coordinates are pixel indices: pixel (u, v) has its centre at (u, v).
struct StereoCamera {
  int width = 640;                  // pixels
  int height = 480;                 // pixels
  double focal_px = 600.0;          // focal length f in pixels (square pixels)
  std::optional<double> cx;         // principal point column, pixels; unset: (width - 1) / 2
  std::optional<double> cy;         // principal point row, pixels; unset: (height - 1) / 2
  double baseline_m = 0.30;         // b: right camera this far to the right of the left one
  double height_m = 1.3;            // left camera centre above the road
  double pitch_deg = 0.0;           // positive tilts the optical axes down toward the road
  double max_range_m = 40.0;        // depth beyond which points are dropped and cells unseen

  double principal_u() const { return cx ? *cx : 0.5 * (width - 1); }
  double principal_v() const { return cy ? *cy : 0.5 * (height - 1); }
  // Disparity of a point at depth z (along the optical axis): d = b f / z, pixels.
  double disparity_at_depth(double depth_m) const { return baseline_m * focal_px / depth_m; }
};

enum class Sensor {
  kStereo,  // SGBM disparity from the left/right images
  kIdeal,   // the rendered depth image, optionally with Gaussian disparity noise
};

enum class SgbmMode { kSgbm, kHh, kSgbm3Way, kHh4 };  // cv::StereoSGBM::MODE_*

struct StereoConfig {
  Sensor sensor = Sensor::kStereo;

  // --- Disparity: cv::StereoSGBM (semi-global matching, the paper's [19] on the CPU).
  SgbmMode sgbm_mode = SgbmMode::kSgbm3Way;
  int min_disparity_px = 0;
  int num_disparities = 64;         // search range, a positive multiple of 16
  int block_size_px = 5;            // odd matching window side
  int p1_penalty = 0;               // SGM penalty for |Δd| = 1; 0: 8 · block_size²
  int p2_penalty = 0;               // SGM penalty for |Δd| > 1; 0: 32 · block_size²
  int disp12_max_diff_px = 1;       // left-right check tolerance; negative disables it
  int pre_filter_cap = 63;          // clip of the x-derivative prefilter
  int uniqueness_ratio_pct = 10;    // best cost must win by this margin
  int speckle_window_px = 100;      // largest speckle (pixels) removed; 0 disables the filter
  int speckle_range_px = 2;         // disparity variation inside one speckle, whole pixels
  // SGBM has no texture check (StereoBM's textureThreshold): in textureless regions such as a
  // clear sky its path aggregation drags an object's disparity sideways, which stands as false
  // obstacles at the object's range. Pixels whose mean |∂I/∂u| over a texture_window_px square
  // is below min_texture_grey (grey levels per pixel) get no disparity. 0 disables the check.
  double min_texture_grey = 0.25;
  int texture_window_px = 9;        // odd
  // SGBM fattens foreground objects at depth discontinuities: background pixels beside an
  // object's outline inherit the object's disparity, typically off by 0.5-1 px from it, and
  // the pixels bordering the holes its left-right and uniqueness checks leave (occlusions)
  // barely passed those checks. Such points stand as obstacle cells 1 m and more behind or in
  // front of an object at 10-20 m: on the scenarios, 79-87% of the obstacle points in cells
  // the ideal sensor does not confirm are road or sky pixels, most within 5 px of an object
  // whose disparity they took. A pixel is dropped when the square of side
  // 2·discontinuity_radius_px + 1 around it holds a pixel without disparity, or disparities
  // spanning more than discontinuity_max_step_px. A flat road spans 0.23 px per row (b / h),
  // so the step must exceed that over the window. Radius 0 disables the filter.
  int discontinuity_radius_px = 3;
  double discontinuity_max_step_px = 2.0;
  // SGBM's sub-pixel step fits a parabola to path-aggregated costs, whose neighbours differ from
  // the minimum by about the penalty P1 on both sides: the result locks to whole disparities
  // (on a textured fronto-parallel wall at 20-26 m the median error is round(d) - d, mean
  // 0.16 px, up to 0.34 px), so an object approached slowly seems to keep its depth, then jumps.
  // With subpixel_window_px > 0 each matched pixel's disparity is refined from the nearest whole
  // disparity D by one Gauss-Newton step of I_L(u) = I_R(u - d) over a window of that many
  // pixels along the row (1-D Lucas-Kanade: d = D + Σ g (I_R(u - D) - I_L) / Σ g², g = ∂I_R/∂u
  // at u - D, clamped to ±0.6 px), cut where the whole disparity steps by more than one pixel.
  // One row high, because a road's disparity changes from row to row. On that wall: 0.016 px;
  // road depths within σ_z: 94 % against SGBM's 77 % (21 px). Off by default until a multi-seed
  // sweep of the scenarios shows it helps the tracker (one seed moved the checks both ways).
  int subpixel_window_px = 0;  // 0: SGBM's own sub-pixel values; else odd

  // --- Ideal sensor: rendered depth → disparity, plus Gaussian noise of this σ_d (pixels).
  double ideal_sigma_d_px = 0.0;

  // --- Road surface: RANSAC plane on near points plus least-squares refinement.
  double road_min_z_m = 4.0;              // near region used for the fit (ground visible
  double road_max_z_m = 20.0;             //   from ~3.3 m at 1.3 m height, 480 rows)
  double road_max_abs_x_m = 6.0;
  double road_prior_band_m = 1.0;         // only points within ±this of y = 0 may be road
  double road_inlier_threshold_m = 0.08;  // point-to-plane distance of an inlier
  int road_ransac_iterations = 100;
  int road_ransac_sample_points = 2000;   // candidates subsampled for hypothesis scoring
  int road_ransac_seed = 1;               // fixed: the fit of a frame is repeatable
  double road_max_tilt_deg = 10.0;        // hypotheses whose normal leaves vertical by more are rejected
  int road_min_inliers = 300;             // fewer: keep the nominal road y = 0 (RoadPlane::fitted false)

  // --- Elevation map and raw obstacle cells ([16]).
  double min_obstacle_height_m = 0.25;    // points this far above the fitted road or more ...
  double max_obstacle_height_m = 3.0;     // ... and at most this high are obstacle points
  int min_points_per_cell = 3;            // absolute floor of obstacle points in a cell
  // A cell is an obstacle when its obstacle-point count reaches min_density_ratio times the
  // count expected from a vertical surface density_reference_height_m tall filling the cell's
  // width at the cell's range (see expected_vertical_surface_count in elevation_map.h).
  double min_density_ratio = 0.15;
  double density_reference_height_m = 0.5;
  double density_sigma_d_px = 0.25;       // σ_d of eq. 15 spreading a surface over rows

};

// Every settable key: "stereo.<field>" and "camera.<field>".
const params::ParameterTable<StereoConfig>& stereo_parameters();
const params::ParameterTable<StereoCamera>& camera_parameters();

// nullopt when valid: every field in its declared range, then the rules between fields.
std::optional<params::ParameterError> validate(const StereoConfig& config);
std::optional<params::ParameterError> validate(const StereoCamera& camera);
// The stage's entry check: throws StereoError with validate's message.
void require_valid(const StereoCamera& camera, const StereoConfig& config);

std::string to_string(Sensor sensor);
std::string to_string(SgbmMode mode);

}  // namespace pgt::stereo
