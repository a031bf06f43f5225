#include "evaluation/scenario/input_limits.h"

#include <cmath>
#include <sstream>
#include <string>

namespace pgt::eval {
namespace {

std::string number_text(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

}  // namespace

std::optional<params::ParameterError> input_beyond_limits(const Scenario& scenario, const stereo::StereoCamera& camera,
                                                          const stereo::StereoConfig& stereo,
                                                          const grid::TrackerConfig& tracker) {
  if (stereo.sensor == stereo::Sensor::kStereo &&
      static_cast<long long>(stereo.min_disparity_px) + stereo.num_disparities >= camera.width)
    return params::ParameterError{
        "stereo.min_disparity_px",
        std::to_string(stereo.min_disparity_px) + " + stereo.num_disparities " + std::to_string(stereo.num_disparities) +
            " must be below camera.width (" + std::to_string(camera.width) + "): SGBM searches that many columns"};
  const double bins = std::ceil(360.0 / tracker.occlusion_bin_deg);
  if (!(bins <= static_cast<double>(InputLimits::kMaxOcclusionBins)))
    return params::ParameterError{"tracker.occlusion_bin_deg",
                                  number_text(tracker.occlusion_bin_deg) + " deg gives " + number_text(bins) +
                                      " occlusion bins, beyond the limit of " +
                                      std::to_string(InputLimits::kMaxOcclusionBins) + " (docs/limits.md): at least " +
                                      number_text(360.0 / InputLimits::kMaxOcclusionBins) + " deg"};
  if (scenario.panel_frames.size() > InputLimits::kMaxPanelFrames)
    return params::ParameterError{"panel_frames", std::to_string(scenario.panel_frames.size()) +
                                                      " panels are beyond the limit of " +
                                                      std::to_string(InputLimits::kMaxPanelFrames) +
                                                      " (docs/limits.md): a PNG of about 0.4 MB each"};
  return std::nullopt;
}

}  // namespace pgt::eval
