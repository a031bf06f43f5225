#include "evaluation/scenario/parameters.h"

namespace pgt::eval {
const params::ParameterTable<EvaluationConfig>& evaluation_parameters() {
  using C = EvaluationConfig;
  using params::number;
  static const params::ParameterTable<C> table({
      number("evaluation.visible_min_cells", &C::visible_min_cells, "[1, inf)", "cells",
             "ground-truth cells an object needs to count as visible"),
      number("evaluation.dynamic_speed_mps", &C::dynamic_speed_mps, "[0, inf)", "m/s",
             "truth: a cell is dynamic when its actor moves faster"),
      number("evaluation.measurement_every", &C::measurement_every, "[0, inf)", "frames",
             "frames between stereo-versus-ideal quality samples; 0: none"),
      number("evaluation.video_every", &C::video_every, "[0, inf)", "frames", "frames between video panels; 0: no video"),
      number("evaluation.close_pair_m", &C::close_pair_m, "(0, inf)", "m", "objects closer than this form a pair for separation"),
      number("evaluation.track_gate_m", &C::track_gate_m, "(0, inf)", "m",
             "a track stands for an actor when their centres are this close or their boxes overlap"),
      params::choice<C, ObjectSpeed>("evaluation.object_speed", &C::object_speed,
                                     {{"mean", ObjectSpeed::kMean}, {"information", ObjectSpeed::kInformation}},
                                     "an object's grid speed from its truth cells: mean (occupancy-weighted, the paper's) or "
                                     "information (occupancy x inverse velocity covariance, + 0.01 (m/s)^2 per axis)"),
  });
  return table;
}

std::optional<params::ParameterError> validate(const EvaluationConfig& config) { return evaluation_parameters().check(config); }

}  // namespace pgt::eval
