#include "evaluation/scenario/sumocfg_defaults.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "evaluation/scenario/work_limits.h"
#include "sim/ego_choice.h"
#include "sim/simulation.h"

namespace pgt::eval {

void resolve_sumocfg_defaults(Scenario& s, std::uint64_t seed, const std::function<void(const std::string&)>& note,
                              std::optional<int> frame_needed) {
  const bool choose = s.ego == "auto";
  const bool frames_from_end = s.bare_sumocfg && !s.frames_set;
  if (!choose && !frames_from_end) return;
  if (auto beyond = frames_beyond_limit(s.frames)) throw ScenarioError("frames: " + *beyond);
  Scenario seeded = s;
  seeded.sumo_seed = seed;
  seeded.ego.clear();
  const sim::SimulationConfig config = simulation_config(seeded);
  // Bounded: the run's frames when given, else the configuration's end, at most the frame limit
  // (without an end, the default frames); one frame to render needs a window around it.
  double horizon = s.frames_set ? (s.frames - 1) * s.dt : (WorkLimits::kMaxFrames - 1) * s.dt;
  // A run of given frames starts at its ego's departure: the automatic ego is looked for among the
  // vehicles departing within sumo.ego_search_s, each over its own frames (a configuration's
  // traffic often builds up: its first vehicles drive on empty roads).
  sim::EgoSearch search;
  if (choose && s.frames_set && !frame_needed) {
    search.window_steps = static_cast<std::size_t>(s.frames);
    search.departure_within_s = s.ego_search_s;
    horizon += s.ego_search_s;
  }
  if (frame_needed) horizon = std::min(horizon, (*frame_needed + kRenderWindowFrames) * s.dt);
  sim::TrackRecording tracks;
  try {
    // Without an end, the default frames bound a run; a frame to render, its window.
    tracks = sim::record_tracks(config, horizon,
                                frame_needed || s.frames_set ? horizon : (s.frames - 1) * s.dt,
                                static_cast<std::size_t>(WorkLimits::kMaxPrePassSamples));
  } catch (const sim::SimulationError& e) {
    throw ScenarioError(e.what());
  }
  if (note && !tracks.limit_reached.empty()) note("ego pre-pass: " + tracks.limit_reached);
  sim::ViewCone cone;
  cone.half_fov_rad = std::atan(0.5 * s.camera.width / s.camera.focal_px);
  cone.range_m = s.camera.max_range_m;
  const sim::EgoChoice choice = sim::choose_ego(tracks.steps, cone, search);
  if (choose) {
    if (choice.empty()) throw ScenarioError(s.sumocfg.string() + ": --ego auto: no vehicle departs");
    const sim::EgoCandidate* best = &choice.best();
    if (frame_needed) {  // the best of those still there at the frame to render
      for (const auto& c : choice.ranking) {
        if (static_cast<long>(c.steps_present) > *frame_needed) {
          best = &c;
          break;
        }
      }
    }
    s.ego = best->id;
    s.ego_auto = true;
    if (note) {
      if (best == &choice.best()) note("ego auto: " + sim::describe(choice));
      else note("ego auto: " + best->id + " (" + std::to_string(best->actor_frames) + " actor-frames in view, the most of the vehicles there at frame " +
                std::to_string(*frame_needed) + "; " + sim::describe(choice) + " leaves before)");
    }
  }
  if (!frames_from_end) return;
  const sim::EgoCandidate* ego = nullptr;
  for (const auto& c : choice.ranking)
    if (c.id == s.ego) ego = &c;
  if (!ego) return;  // never departs within the configuration's time: the run says so
  s.frames = static_cast<int>(ego->steps_present);
  s.frames_set = true;
  if (note) {
    std::ostringstream line;
    line.precision(6);
    line << "frames: " << s.frames << " (t=" << ego->first_time_s << ".." << ego->last_time_s << " s: from the ego's departure ";
    const bool leaves = ego->first_step + ego->steps_present < tracks.steps.size();
    if (leaves) line << "until it leaves the simulation";
    else if (tracks.horizon_reached && frame_needed) line << "to the window around --frame " << *frame_needed;
    else if (tracks.horizon_reached) line << "to the limit of " << WorkLimits::kMaxFrames << " frames (docs/limits.md)";
    else if (!tracks.limit_reached.empty()) line << "until the pre-pass's bound";
    else if (tracks.end_time_s < 0) line << "on; the configuration has no end time, so the default frames bound it";
    else line << "to the configuration's end";
    const bool cut = leaves || tracks.horizon_reached || !tracks.limit_reached.empty();
    if (tracks.end_time_s >= 0) line << (cut ? "; the configuration ends at " : " at ") << tracks.end_time_s << " s";
    line << ")";
    note(line.str());
  }
}

std::string no_actor_warning(const std::string& ego, int frames, bool ego_was_auto) {
  std::string w = "the ego '" + ego + "' saw no actor in " + std::to_string(frames) + " frames; ";
  w += ego_was_auto ? "it was --ego auto's best guess (most actors ahead in a pre-pass); try another --ego ID or more --frames"
                    : "try --ego auto or another --ego ID";
  return w;
}

}  // namespace pgt::eval
