#pragma once
// Work a run could not finish: refused before anything starts, in one line naming the key, the
// documented limit (docs/limits.md) and an estimate of the time or memory it would take. The
// limits are far beyond any scenario here (the largest: a few thousand frames of 640 x 480).
// Checked through the scenario's registry (scenario.cpp): frames in its own row, the pixels as a
// camera.* key is set, the RANSAC tests and particles once every setting is in. Uses the stages'
// configs and params/ only.
#include <optional>

#include "params/parameter_table.h"
#include "tracker/grid/tracker_config.h"
#include "tracker/stereo/stereo_config.h"

namespace pgt::eval {

struct WorkLimits {
  static constexpr int kMaxFrames = 100'000;                           // 83 min at 20 Hz
  static constexpr long long kMaxPixels = 4'194'304;                   // 2048 x 2048, 13.7 x 640 x 480
  static constexpr long long kMaxRansacTestsPerFrame = 1'000'000'000;  // iterations x sample points
  static constexpr long long kMaxParticles = 100'000'000;              // rows x cols x particles_per_cell
  static constexpr long long kMaxPrePassSamples = 20'000'000;         // actor-steps the ego pre-pass keeps
};

// The rough costs behind the estimates, measured on this bench (docs/limits.md).
struct WorkCosts {
  static constexpr double kFrameSeconds = 0.1;             // one 640 x 480 frame, stereo, 64 disparities
  static constexpr double kCacheBytesPerFrame = 190e3;     // the sensor cache's recording of one frame
  static constexpr double kRansacTestSeconds = 1e-9;       // one point against one plane
  static constexpr double kParticleBytes = 2 * 16;         // a particle, twice while resampling
};

// `frames` (any origin) beyond WorkLimits::kMaxFrames: the message, else nullopt.
std::optional<std::string> frames_beyond_limit(long long frames);

// The camera's pixels beyond WorkLimits::kMaxPixels (num_disparities for the time estimate).
std::optional<std::string> pixels_beyond_limit(const stereo::StereoCamera& camera, int num_disparities);

// The stages' work per frame beyond a limit: the road fit's RANSAC tests, the tracker's
// particles; the key is the one the message is about.
std::optional<params::ParameterError> work_beyond_limits(const stereo::StereoConfig& stereo,
                                                         const grid::TrackerConfig& tracker);

}  // namespace pgt::eval
