#pragma once
// The evaluation's own parameters and the one dispatcher from a dotted key to the stage whose
// table declares it (tracker., stereo., reconstruction., objects., evaluation.). Each stage's keys are
// declared in that stage's config (tracker/grid/tracker_config.cpp, ...); nothing here repeats them.
#include <optional>
#include <string_view>
#include <vector>

#include "tracker/grid/parameter_table.h"
#include "tracker/grid/tracker_config.h"
#include "tracker/objects/object_config.h"
#include "tracker/reconstruction/reconstruction_config.h"
#include "tracker/stereo/stereo_config.h"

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

// The configurations a stage key can set.
struct StageParameters {
  grid::TrackerConfig& tracker;
  stereo::StereoConfig& stereo;
  recon::ReconstructionConfig& reconstruction;
  objects::ObjectConfig& objects;
  EvaluationConfig& evaluation;
};

// True for keys under tracker., stereo., reconstruction., objects. and evaluation.
bool is_stage_key(std::string_view key);

// Sets one stage key through its stage's table: nullopt, or the error (unknown key, unreadable
// value, out of range); the configs are unchanged then.
std::optional<params::ParameterError> set_stage_parameter(const StageParameters& stages, std::string_view key,
                                                          std::string_view value);

// The first rule any of the five configs breaks.
std::optional<params::ParameterError> validate(const StageParameters& stages);

// Every stage key's declaration (type, default, range, unit, doc), stage by stage.
std::vector<params::ParameterInfo> stage_parameter_infos();

}  // namespace pgt::eval
