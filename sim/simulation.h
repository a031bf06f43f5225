#pragma once
// The SUMO world, in-process through libsumo. This header is libsumo-free: the adapter's
// state lives in simulation.cpp and frames come out as plain data (sim/sim_types.h).
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "params/parameter_error.h"
#include "sim/ego_choice.h"
#include "sim/odometry.h"
#include "sim/sim_types.h"

namespace pgt::sim {

// Every failure of the simulation stage: bad configuration, SUMO load/step errors (with
// SUMO's own error log text), unknown ids, an ego that leaves. The message names the
// file or the id.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Something that happened to the ego that a user should know (see Simulation::events()).
struct WorldEvent {
  int frame = 0;        // the first frame that shows it; for the end, the number of frames delivered
  std::string text;     // one line
  bool end = false;     // the world ended for the ego here
};

struct StaticObstacle {
  std::string id;
  std::string type = "pole";       // pole | sign | box (kept as the actor's subtype)
  double x = 0, y = 0;             // box centre, world m
  double heading_rad = 0;          // CCW from east
  double length_m = 0.3, width_m = 0.3, height_m = 2.5;
};

// Piecewise-linear speed over simulation time: (time_s, speed_mps) knots, times increasing.
// Before the first knot the first speed holds, after the last the last one.
struct SpeedProfile {
  std::vector<std::pair<double, double>> knots;
  double at(double time_s) const;
};

struct SimulationConfig {
  std::filesystem::path sumocfg;   // the .sumocfg file
  std::string ego_id;              // empty: the first vehicle to depart becomes the ego
  std::uint64_t seed = 1;          // SUMO --seed (folded to 31 bits above 2^31 - 1) and the odometry noise generator
  double dt_s = 0.05;              // SUMO step length
  OdometryNoise odometry;
  double baseline_m = 0.30;        // stereo baseline: the rig origin is baseline/2 left of the front bumper
  std::vector<StaticObstacle> static_obstacles;
  double range_of_interest_m = 80; // actors whose box centre is within this distance of the rig
  // Scripted exact speeds (setSpeedMode(0) + setSpeed) by vehicle id, applied from departure.
  std::map<std::string, SpeedProfile> speed_profiles;
  double max_wait_for_ego_s = 3600;  // simulated time to wait for the ego to depart
  // SUMO's --lanechange.duration, s, unless the configuration or extra_sumo_options set it or
  // --lateral-resolution (the sublane model moves sideways continuously itself); 0: SUMO's own
  // default, a lane change within one step (a car jumps 3 m across between two frames).
  double lane_change_s = 5;
  std::vector<std::string> extra_sumo_options;
};

// The first problem of the config, keyed "SimulationConfig.<field>" (the sumocfg missing or not a
// file, a step or size out of range, the odometry's own validate(), a static obstacle or speed
// profile, a SUMO option the adapter must set itself); nullopt when usable. The constructor and
// record_tracks throw SimulationError("invalid simulation config: " + its text).
std::optional<params::ParameterError> validate(const SimulationConfig& config);

// One SUMO run. libsumo is a process-wide singleton: only one Simulation may exist at a
// time (a second constructor throws SimulationError); the destructor closes SUMO so the
// next one can start.
class Simulation {
 public:
  explicit Simulation(const SimulationConfig& config);  // loads SUMO and steps until the ego exists
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // The current frame (frame 0 after construction), then advances one step per call; nullopt
  // once the world has ended for the ego: it left the simulation (arrived at the end of its route,
  // or was removed) or SUMO teleported it (a jam's time-to-teleport, or a collision), because a
  // teleported camera sees a different world without any motion that odometry could report.
  // end_reason() then says which, when and after how many frames, in one line. Throws
  // SimulationError on SUMO errors.
  std::optional<Frame> try_next();
  // As try_next(), but an ended world is a SimulationError with end_reason() as its message.
  Frame next();

  // One line per thing that happened to the ego that a user should know, in order: collisions
  // (SUMO's collider and victim, and what SUMO did), a departure later than scheduled, the end.
  const std::vector<WorldEvent>& events() const;
  const std::string& end_reason() const;  // empty while the world goes on

  const RoadGeometry& road() const;
  // The configuration's drawn polygons and its POIs (sim/scenery.h), read once at load.
  const Scenery& scenery() const;
  const std::string& ego_id() const;
  const SimulationConfig& config() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// The tracks of one SUMO run without rendering, for the automatic ego (sim/ego_choice.h).
struct TrackRecording {
  std::vector<TrackStep> steps;  // one per simulation step, after it (as Simulation's frames)
  double end_time_s = -1;        // the configuration's <end>; < 0: none given
  bool horizon_reached = false;  // stopped at horizon_s before the configuration's end
  // Non-empty when a bound of the pre-pass stopped it (the actor-steps kept, the wait for a first
  // actor): one line saying which, when, and the limit.
  std::string limit_reached;
};

// One bounded SUMO run of config's file with its seed, step length and extra options (its ego,
// speed profiles and static obstacles play no part): every vehicle and walking person after each
// step, until the configuration's end time and at most horizon_s after the first actor appears
// (horizon_if_no_end_s when the configuration has no end), stopping early once no vehicle or
// person is left or expected. Bounded whatever the configuration says: it stops once it holds
// max_actor_samples actor-steps (memory: a city's thousands of vehicles over hours), or when no actor
// has appeared within config.max_wait_for_ego_s; limit_reached says so. Opens and closes its own
// simulation: throws SimulationError when a Simulation is open, or on SUMO errors.
TrackRecording record_tracks(const SimulationConfig& config, double horizon_s, double horizon_if_no_end_s,
                             std::size_t max_actor_samples);

}  // namespace pgt::sim
