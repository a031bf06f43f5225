#pragma once
// The evaluation's own parameters (evaluation.*), declared in evaluation_parameters() as every
// stage declares its own (params/parameter_table.h). The registry that dispatches a dotted key to
// its stage's table is scenario_registry() (scenario.h).
#include <optional>

#include "params/parameter_table.h"

namespace pgt::eval {

// The evaluation's own parameters (`evaluation.<field>` in the scenario or --set).
// How an object's speed is read from the grid cells that truth attributes to it.
enum class ObjectSpeed {
  kMean,         // docs/outputs.md, the seed paper's follow-the-leader method: occupancy-weighted mean velocity
  kInformation,  // occupancy x inverse velocity covariance weighted: each cell counts along the
                 // directions its particles constrain (a car's side says little about speed along it)
};

struct EvaluationConfig {
  int visible_min_cells = 5;          // ground-truth cells an object needs to count as visible
  double dynamic_speed_mps = 0.5;     // truth: a cell is dynamic when its actor moves faster
  int measurement_every = 5;          // frames between stereo-versus-ideal quality samples
  int video_every = 2;                // frames between video panels (0: no video)
  double close_pair_m = 2.0;          // objects closer than this form a pair for separation
  double track_gate_m = 2.5;          // a track stands for an actor when their centres are this close or their boxes overlap
  ObjectSpeed object_speed = ObjectSpeed::kMean;
};

const params::ParameterTable<EvaluationConfig>& evaluation_parameters();
std::optional<params::ParameterError> validate(const EvaluationConfig& config);

}  // namespace pgt::eval
