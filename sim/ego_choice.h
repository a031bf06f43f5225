#pragma once
// The automatic ego (`--ego auto`): which vehicle of a SUMO run has the most other actors in its
// camera's view. A plain function of plain data (no libsumo): the tracks come from a cheap pre-pass
// over the configuration without rendering (sim/simulation.h: record_tracks).
//
// The count is a proxy of what the camera sees: for each step and candidate vehicle, the other
// moving actors (vehicles and walking persons faster than ViewCone::min_speed_mps, the bench's dynamic
// threshold: a queue at a red light is not worth following) whose box centre lies ahead of its front bumper within
// range and inside the horizontal field of view, summed over the steps. Occlusion, actor size and
// the camera's offset from the bumper are ignored.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace pgt::sim {

// One actor at one step, SUMO world frame (x east, y north).
struct TrackSample {
  std::string id;
  bool vehicle = true;       // false: a walking person (never a candidate ego)
  double front_x = 0, front_y = 0;  // front-bumper centre (SUMO's getPosition)
  double heading_rad = 0;    // CCW from east
  double length_m = 0;       // the box centre is length/2 behind the front
  double speed_mps = 0;      // only moving actors count (an ego in a queue sees parked cars)
};

struct TrackStep {
  double time_s = 0;
  std::vector<TrackSample> actors;
};

struct ViewCone {
  double half_fov_rad = 0;   // atan(width / 2 / focal)
  double range_m = 40;       // camera max range
  double min_speed_mps = 0.5;  // slower actors do not count
  bool valid() const;
};

struct EgoCandidate {
  std::string id;
  std::size_t first_step = 0;  // the step where it first appears (earlier: departed earlier)
  std::size_t first_index = 0; // its place in that step's list (SUMO's order: departure order)
  double first_time_s = 0, last_time_s = 0;
  std::size_t steps_present = 0;  // contiguous steps from its first one (a real run's frames)
  long actor_frames = 0;       // sum over its first EgoSearch::window_steps steps of the other actors in view
};

// Which vehicles are candidates, and over how many of their steps each is ranked.
struct EgoSearch {
  // A run's frames start at its ego's departure: each candidate counts its own first window_steps
  // steps (the run's frames), wherever they fall in the recording.
  std::size_t window_steps = SIZE_MAX;
  // Only vehicles that first appear at most this long after the recording's first actor are
  // candidates (the recording must hold their whole window to rank them fairly).
  double departure_within_s = std::numeric_limits<double>::infinity();
};

struct EgoChoice {
  // Every candidate vehicle, best first: most actor_frames, ties to the earliest departure (first step,
  // then the place in that step's list, which is SUMO's departure order).
  std::vector<EgoCandidate> ranking;
  double span_s = 0;           // time covered by the tracks (steps x step length)
  EgoSearch search;            // as given to choose_ego
  bool empty() const { return ranking.empty(); }
  const EgoCandidate& best() const { return ranking.front(); }
};

// `other` inside `view` of a camera (any speed) at `front` looking along `heading_rad`.
bool in_view(const TrackSample& camera, const TrackSample& other, const ViewCone& view);

EgoChoice choose_ego(const std::vector<TrackStep>& steps, const ViewCone& view, const EgoSearch& search = {});

// "<id> (<N> moving actor-frames in view over <T> s; next best <id2> with <M>)", or with a window
// "<id> (<N> moving actor-frames in view in its first <W> frames from t=<T0> s; next best ...; of the
// vehicles departing within <S> s)"; "" when empty.
std::string describe(const EgoChoice& choice);

}  // namespace pgt::sim
