#include "evaluation/pipeline/sumocfg_defaults.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#include "sim/ego_choice.h"
#include "sim/simulation.h"

namespace pgt::eval {

void resolve_sumocfg_defaults(Scenario& s, std::uint64_t seed, const std::function<void(const std::string&)>& note) {
  const bool choose = s.ego == "auto";
  const bool frames_from_end = s.bare_sumocfg && !s.frames_set;
  if (!choose && !frames_from_end) return;
  Scenario seeded = s;
  seeded.sumo_seed = seed;
  seeded.ego.clear();
  const sim::SimulationConfig config = simulation_config(seeded);
  // Bounded: the run's frames when given, else the configuration's end (without one, the default frames).
  const double horizon = s.frames_set ? (s.frames - 1) * s.dt : std::numeric_limits<double>::infinity();
  sim::TrackRecording tracks;
  try {
    tracks = sim::record_tracks(config, horizon, (s.frames - 1) * s.dt);
  } catch (const sim::SimulationError& e) {
    throw ScenarioError(e.what());
  }
  sim::ViewCone cone;
  cone.half_fov_rad = std::atan(0.5 * s.camera.width / s.camera.focal_px);
  cone.range_m = s.camera.max_range_m;
  const sim::EgoChoice choice = sim::choose_ego(tracks.steps, cone);
  if (choose) {
    if (choice.empty()) throw ScenarioError(s.sumocfg.string() + ": --ego auto: no vehicle departs");
    s.ego = choice.best().id;
    s.ego_auto = true;
    if (note) note("ego auto: " + sim::describe(choice));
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
    else if (tracks.end_time_s < 0) line << "on; the configuration has no end time, so the default frames bound it";
    else line << "to the configuration's end";
    if (tracks.end_time_s >= 0) line << (leaves ? "; the configuration ends at " : " at ") << tracks.end_time_s << " s";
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
