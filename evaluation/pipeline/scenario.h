#pragma once
// The scenario.yaml contract (DESIGN.md §5), parsed into plain data. yaml-cpp stays in
// scenario.cpp; every error is a ScenarioError whose message reads "file:line: key: what".
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/simulation.h"

namespace pgt::eval {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CameraSpec {
  int width = 640, height = 480;   // px
  double focal_px = 600;
  double baseline_m = 0.30;
  double height_m = 1.3;           // above the road
  double pitch_deg = 0.0;          // positive: optical axis tilted down
  double cx = -1, cy = -1;         // principal point, px; < 0: image centre
  double max_range_m = 40;
};

struct OdometrySpec {
  double speed_noise_mps = 0, yaw_rate_noise_dps = 0;  // Gaussian std
  double speed_bias_mps = 0, yaw_rate_bias_dps = 0;    // constant offsets
};

// Which statistic of a check's values over a suite's seeds is held against its bounds.
enum class CheckOver { kMedian, kMean, kWorst, kEvery };
const char* to_string(CheckOver over);

struct CheckSpec {
  std::string metric;              // a metrics.json key, e.g. objects.leader.speed_mae_kmh
  std::optional<double> min, max;  // at least one is set
  int line = 0;                    // in scenario.yaml, for messages
  CheckOver over = CheckOver::kMedian;     // `over:` median (default) | mean | worst | every
  std::optional<std::string> expect_fail;  // `expect_fail: "why"`: a known failure, reported, not fatal
};

struct StaticObstacleSpec {
  std::string id, type;            // type: pole | sign | box
  double x = 0, y = 0;             // box centre, SUMO world m
  double heading_deg = 0;          // CCW from east
  double length_m = 0, width_m = 0, height_m = 0;  // defaults by type when not given
};

struct Scenario {
  std::string name;
  std::filesystem::path dir, sumocfg;  // sumocfg: resolved against dir
  // sumo.generator: SUMO inputs written from `parameters` at run time (scenario_generator.h).
  std::string generator;
  // The generator's parameters by name (`parameters:`, then --set param.NAME=V): every one, with
  // defaults filled in at load; resolved ("auto" replaced) once the inputs are generated.
  std::map<std::string, std::string> parameters;
  std::string ego;                     // empty: the first vehicle to depart
  int sumo_seed = 1;
  int frames = 400;
  bool frames_set = false;             // frames given (file, --set, --frames); else a generator chooses
  double dt = 0.05;                    // s
  std::string sensor = "stereo";       // stereo | ideal
  CameraSpec camera;
  OdometrySpec odometry;
  std::vector<StaticObstacleSpec> static_obstacles;
  // sumo.speed_profiles: vehicle id -> (time_s, speed_mps) knots, scripted exactly by the sim.
  std::map<std::string, std::vector<std::pair<double, double>>> speed_profiles;
  double range_of_interest_m = 80;     // sim.range_of_interest_m
  // Raw "tracker.X", "stereo.X", "reconstruction.X", "evaluation.X" scalars, validated by each
  // module's own key table.
  std::map<std::string, std::string> params;
  std::vector<CheckSpec> checks;
  std::vector<int> panel_frames;
};

// dir_or_yaml: a scenario directory (its scenario.yaml) or the yaml file itself.
Scenario load_scenario(const std::filesystem::path& dir_or_yaml);

// A bare SUMO configuration with built-in defaults; ego empty: the first vehicle to depart.
Scenario scenario_from_sumocfg(const std::filesystem::path& cfg, const std::string& ego);

// --set KEY=VALUE. Throws ScenarioError("--set KEY: what") on unknown keys and invalid values
// outside the raw blocks (those are stored as given); param.NAME sets a generator parameter.
void apply_override(Scenario& scenario, const std::string& dotted_key, const std::string& value);

// The simulation stage's configuration for this scenario (rig offset from the camera baseline,
// odometry noise in SI units, static obstacles in radians).
sim::SimulationConfig simulation_config(const Scenario& scenario);

}  // namespace pgt::eval
