#pragma once
// Parameters of the object reconstruction stage (paper section VIII). Every field has a
// default; units are in the names. Each field is declared once more, with key, range, unit and
// doc, in reconstruction_parameters(): `--set reconstruction.<field>`, the scenario's block,
// validation and `pgt params` read it.
#include <optional>

#include "params/parameter_table.h"

namespace pgt::recon {

struct ReconstructionConfig {
  // --- Point selection (section VIII.A: road points and points outside the space of
  // interest are not obstacle points, Fig. 5b). Heights are y above the road plane.
  float min_height_m = 0.2f;  // below: road points (stereo noise on the road is ~0.1 m)
  float max_height_m = 3.0f;  // above: overhanging structures, not traffic participants

  // --- Motion of a point, from its tracking-grid cell (eq. 2).
  // A cell slower than this is static (no motion), whatever its velocity says.
  float static_speed_mps = 0.5f;  // the bench's truth threshold for "dynamic" (docs/outputs.md: moving)
  // When true, a cell must also carry the tracker's 2-sigma dynamic flag to count as moving.
  bool require_dynamic_flag = false;

  // --- Polar grid (section VIII.A, Fig. 5c): cell size proportional to the range.
  float polar_angle_step_deg = 1.0f;     // angular width: 0.17 m at 10 m
  float polar_half_fov_deg = 60.0f;      // sectors cover azimuth atan2(x, z) in [-this, +this]
  float polar_min_range_m = 1.0f;        // points nearer than this are ignored
  float polar_max_range_m = 60.0f;       // points farther than this are ignored
  float polar_range_cell_fraction = 0.02f;  // radial depth of a cell / its inner range: 0.2 m at 10 m
  int min_points_per_cell = 2;           // sparser cells are stereo noise and are not labelled

  // --- Circular orientation histograms (Fig. 6c, Fig. 9c; eq. 20-21).
  float histogram_bin_deg = 5.0f;  // the paper's 5° bins; must divide 360
  // A polar cell moves when at least this fraction of its points move.
  float cell_moving_fraction = 0.5f;

  // --- Labelling (Fig. 7; the journal version's neighbours).
  bool use_motion = true;        // false: vicinity alone (Fig. 13); true: vicinity + motion (Fig. 14)
  int neighbour_reach_cells = 2; // grid distance < 3 in angle and range indices (journal version)
  // Depth coherency: the mean point ranges of two neighbouring cells may differ by at most
  // max(max_depth_gap_m, max_depth_gap_fraction * range).
  float max_depth_gap_m = 0.5f;
  float max_depth_gap_fraction = 0.03f;
  float max_orientation_difference_deg = 30.0f;  // both moving: orientation agreement
  float max_speed_difference_fraction = 0.3f;    // both moving: |Δspeed| < this * larger speed
  // Exactly one side moving (Fig. 7's special cases). "Unknown" means the tracker had no
  // velocity for the cell's points; "static" means it measured a speed below the threshold.
  bool join_unknown_with_moving = true;  // missing information does not contradict motion
  bool join_static_with_moving = false;  // a measured static cell is a different object

  // --- Objects and their orientation (section VIII.B).
  int min_object_points = 10;              // smaller groups are dropped as clutter
  int min_motion_peak_points = 5;          // eq. 21 needs this many votes in the largest peak
  // ... and this share of all motion votes: above 0.5, so two equal opposed peaks (two
  // merged pedestrians passing) give no orientation rather than an arbitrary one.
  float min_motion_peak_fraction = 0.6f;
  float min_moving_point_fraction = 0.3f;  // ... and this share of the points in the bounds move
};

// Every settable key, "reconstruction.<field>".
const params::ParameterTable<ReconstructionConfig>& reconstruction_parameters();

// nullopt when valid: every field in its declared range, then the rules between fields.
std::optional<params::ParameterError> validate(const ReconstructionConfig& config);

}  // namespace pgt::recon
