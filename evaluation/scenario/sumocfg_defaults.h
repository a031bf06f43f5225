#pragma once
// The defaults of a run on a bare SUMO configuration (`--sumocfg FILE`): the ego `auto` (the
// vehicle with the most other actors in its camera's view, sim/ego_choice.h) unless --ego names
// one, and frames up to the configuration's own end time unless --frames is given.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "evaluation/scenario/scenario.h"

namespace pgt::eval {

// When scenario.ego is "auto", or the scenario is a bare sumocfg without frames given: one bounded
// SUMO pre-pass without rendering (sim::record_tracks, with the run's seed, dt and camera) picks
// the ego and/or sets frames to the ego's frames until the configuration's end (or until it
// leaves, whichever is first; without an <end>, the current default of frames). note gets one
// line per decision ("ego auto: ...", "frames: ..."); scenario.ego_auto tells a chosen ego. Throws ScenarioError when no vehicle departs.
// Nothing happens otherwise (no SUMO run).
//
// The pre-pass is bounded whatever the configuration says (docs/limits.md): frames from its end
// stop at WorkLimits::kMaxFrames, the tracks it keeps at WorkLimits::kMaxPrePassSamples actor-steps,
// the wait for a first actor at sumo.max_wait_for_ego_s; note says when a bound cut it. With
// frame_needed (pgt render --frame N), it covers only frames 0..N + kRenderWindowFrames and the
// automatic ego is the best vehicle still there at frame N.
inline constexpr int kRenderWindowFrames = 100;
void resolve_sumocfg_defaults(Scenario& scenario, std::uint64_t seed,
                              const std::function<void(const std::string&)>& note,
                              std::optional<int> frame_needed = std::nullopt);

// The warning of a run whose ego saw no actor in any frame, with a hint.
std::string no_actor_warning(const std::string& ego, int frames, bool ego_was_auto);

}  // namespace pgt::eval
