#pragma once
// The one shape of every check of a configuration in the project: a config's
//   std::optional<params::ParameterError> validate(const Config&)
// returns the first rule it breaks (the key and what is wrong), or nothing; it neither throws nor
// prints. The boundary that received the config turns the error into its room's exception, adding
// where the value came from: a scenario file's or --set's origin (evaluation/pipeline, exit 2), a
// stage's constructor (std::invalid_argument, StereoError, SimulationError: a caller's mistake).
// Standard C++ alone, so that every room (sim and render too, which know no parameter table) can
// return it without depending on anything else.
#include <string>

namespace pgt::params {

// The dotted key ("tracker.grid.rows", or "CameraRig.focal_px" for a struct no table declares) and
// what is wrong with it ("must be > 0, got 0"). Stage boundaries add where the value came from
// ("FILE:LINE: " or "--set ").
struct ParameterError {
  std::string key;
  std::string message;
  std::string text() const { return key + ": " + message; }
};

}  // namespace pgt::params
