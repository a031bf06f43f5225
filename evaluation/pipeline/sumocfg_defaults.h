#pragma once
// The defaults of a run on a bare SUMO configuration (`--sumocfg FILE`): the ego `auto` (the
// vehicle with the most other actors in its camera's view, sim/ego_choice.h) unless --ego names
// one, and frames up to the configuration's own end time unless --frames is given.
#include <cstdint>
#include <functional>
#include <string>

#include "evaluation/pipeline/scenario.h"

namespace pgt::eval {

// When scenario.ego is "auto", or the scenario is a bare sumocfg without frames given: one bounded
// SUMO pre-pass without rendering (sim::record_tracks, with the run's seed, dt and camera) picks
// the ego and/or sets frames to the ego's frames until the configuration's end (or until it
// leaves, whichever is first; without an <end>, the current default of frames). note gets one
// line per decision ("ego auto: ...", "frames: ..."); scenario.ego_auto tells a chosen ego. Throws ScenarioError when no vehicle departs.
// Nothing happens otherwise (no SUMO run).
void resolve_sumocfg_defaults(Scenario& scenario, std::uint64_t seed,
                              const std::function<void(const std::string&)>& note);

// The warning of a run whose ego saw no actor in any frame, with a hint.
std::string no_actor_warning(const std::string& ego, int frames, bool ego_was_auto);

}  // namespace pgt::eval
