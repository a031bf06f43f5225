#include "evaluation/pipeline/parameters.h"

namespace pgt::eval {
namespace {

bool starts_with(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }

template <class Config>
void append(std::vector<params::ParameterInfo>& out, const params::ParameterTable<Config>& table) {
  for (auto& info : table.describe()) out.push_back(std::move(info));
}

}  // namespace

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

bool is_stage_key(std::string_view key) {
  return starts_with(key, "tracker.") || starts_with(key, "stereo.") || starts_with(key, "reconstruction.") ||
         starts_with(key, "objects.") ||
         starts_with(key, "evaluation.");
}

std::optional<params::ParameterError> set_stage_parameter(const StageParameters& s, std::string_view key,
                                                          std::string_view value) {
  if (starts_with(key, "tracker.")) return grid::tracker_parameters().set(s.tracker, key, value);
  if (starts_with(key, "stereo.")) return stereo::stereo_parameters().set(s.stereo, key, value);
  if (starts_with(key, "reconstruction.")) return recon::reconstruction_parameters().set(s.reconstruction, key, value);
  if (starts_with(key, "objects.")) return objects::object_parameters().set(s.objects, key, value);
  if (starts_with(key, "evaluation.")) return evaluation_parameters().set(s.evaluation, key, value);
  return params::ParameterError{std::string(key), "unknown key"};
}

std::optional<params::ParameterError> validate(const StageParameters& s) {
  if (auto e = grid::validate(s.tracker)) return e;
  if (auto e = stereo::validate(s.stereo)) return e;
  if (auto e = recon::validate(s.reconstruction)) return e;
  if (auto e = objects::validate(s.objects)) return e;
  return validate(s.evaluation);
}

std::vector<params::ParameterInfo> stage_parameter_infos() {
  std::vector<params::ParameterInfo> out;
  append(out, grid::tracker_parameters());
  append(out, stereo::stereo_parameters());
  append(out, recon::reconstruction_parameters());
  append(out, objects::object_parameters());
  append(out, evaluation_parameters());
  return out;
}

}  // namespace pgt::eval
