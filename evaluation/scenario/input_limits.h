#pragma once
// Limits the per-key ranges of the parameter tables cannot state, checked once the scenario's
// stages are configured (a rule of scenario_registry(), checked by make_stage_configs), each refused in one line naming the key and the limit
// (docs/limits.md): combinations that crash a library or overflow a count, and the panels a run
// writes. Beside work_limits.h, which bounds the stages' work.
#include <cstddef>
#include <optional>

#include "evaluation/scenario/scenario.h"
#include "params/parameter_table.h"
#include "tracker/grid/tracker_config.h"
#include "tracker/stereo/stereo_config.h"

namespace pgt::eval {

struct InputLimits {
  static constexpr long long kMaxOcclusionBins = 1'000'000;  // 360 deg / tracker.occlusion_bin_deg
  static constexpr std::size_t kMaxPanelFrames = 1'000;      // panel_frames: a PNG each (~0.4 MB)
};

// The first limit `scenario` (with its configured stages) breaks, else nullopt:
//  - stereo.min_disparity_px + stereo.num_disparities below camera.width (SGBM searches that many
//    columns left of each pixel; OpenCV aborts otherwise, SIGABRT);
//  - 360 / tracker.occlusion_bin_deg at most kMaxOcclusionBins (the occlusion scan's bins: an int
//    that overflowed, then a vector beyond max_size naming no key);
//  - panel_frames at most kMaxPanelFrames (the other lists of scenario.yaml, static_obstacles and the
//    speed profiles' knots, are bounded by the YAML loader's 100 000 nodes: io/yaml_input.h).
std::optional<params::ParameterError> input_beyond_limits(const Scenario& scenario, const stereo::StereoCamera& camera,
                                                          const stereo::StereoConfig& stereo,
                                                          const grid::TrackerConfig& tracker);

}  // namespace pgt::eval
