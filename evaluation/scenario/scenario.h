#pragma once
// The scenario.yaml contract (docs/scenario-file.md), parsed into plain data. yaml-cpp stays in
// scenario.cpp; every error is a ScenarioError whose message reads "FILE:LINE: KEY: what" for
// scenario.yaml and --params files, "--set KEY: what" for the command line.
//
// Overrides apply in order: the scenario file's keys in file order, then each --params file in
// its order, then --set in command-line order; a later value of a key wins.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/scenario/camera_faults.h"
#include "evaluation/scenario/parameters.h"
#include "params/registry.h"
#include "sim/simulation.h"
#include "tracker/grid/tracker_config.h"
#include "tracker/objects/object_config.h"
#include "tracker/reconstruction/reconstruction_config.h"
#include "tracker/stereo/stereo_config.h"

namespace pgt::eval {

// `text` as one line: line breaks and other control characters as escapes (\n, \r, \t, \xNN), so
// that user data inside an error message (a file name, a value, a YAML parser's quote of the
// offending character) cannot break the one-line error contract. Bytes from 0x80 up (UTF-8) stay.
std::string one_line(const std::string& text);

// Bad input: one line (one_line) naming the file, line and key where there is one.
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(const std::string& what) : std::runtime_error(one_line(what)) {}
};

// One `key: value` override and where it came from, so its errors can say so.
struct Setting {
  std::string key, value;
  std::string origin = "--set";  // a file (scenario.yaml, a --params file) or a flag (--set, --param)
  int line = 0;                  // > 0: origin is a file and this its line
  // "FILE:LINE: KEY: what", or "--set KEY: what".
  std::string error(const std::string& what) const;
};

struct OdometrySpec {
  double speed_noise_mps = 0, yaw_rate_noise_dps = 0;  // Gaussian std
  double speed_bias_mps = 0, yaw_rate_bias_dps = 0;    // constant offsets
  double speed_scale_error_pct = 0;                    // speed reads (1 + pct/100) times the truth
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
  std::string ego;                     // empty: the first vehicle to depart; "auto": sumocfg_defaults.h chooses
  bool ego_auto = false;               // the ego was chosen by `auto`
  double ego_search_s = 300;           // sumo.ego_search_s: `auto` ranks vehicles departing within it
  bool bare_sumocfg = false;           // from --sumocfg (scenario_from_sumocfg): frames default to its end time
  std::uint64_t sumo_seed = 1;         // the run's seed unless --seed; SUMO gets it folded to 31 bits
  int frames = 400;
  bool frames_set = false;             // frames given (file, --set, --frames); else a generator chooses
  double dt = 0.05;                    // s
  std::string sensor = "stereo";       // stereo | ideal
  stereo::StereoCamera camera;         // camera.* (what the tracker believes of its camera)
  CameraFaults faults;                 // camera.* faults (camera_faults.h; what it is not told)
  OdometrySpec odometry;
  std::vector<StaticObstacleSpec> static_obstacles;
  // sumo.speed_profiles: vehicle id -> (time_s, speed_mps) knots, scripted exactly by the sim.
  std::map<std::string, std::vector<std::pair<double, double>>> speed_profiles;
  double range_of_interest_m = 80;     // sim.range_of_interest_m
  double lane_change_s = 5;            // sim.lane_change_s
  // The stages' configurations, each setting parsed and checked into them once, when given
  // (apply_override); make_stage_configs adds what the run derives (the camera's baseline and
  // focal length, the seed) where no setting gave it, and the rules between fields.
  grid::TrackerConfig tracker;                 // tracker.*
  stereo::StereoConfig stereo;                 // stereo.*
  recon::ReconstructionConfig reconstruction;  // reconstruction.*
  objects::ObjectConfig objects;               // objects.*
  EvaluationConfig evaluation;                 // evaluation.*
  // Every setting applied, in the order given: where each value came from, for the errors that
  // a rule between fields raises later (the last setting of the key named), and which keys were set.
  std::vector<Setting> settings;
  const Setting* setting_of(const std::string& key) const;  // the last setting of `key`, or nullptr
  // The generator's parameters by name (`parameters:`, then --set param.NAME=V, each checked by the
  // generator's table): every one, with defaults filled in at load; resolved ("auto" replaced) once
  // the inputs are generated.
  std::map<std::string, std::string> parameters;
  std::vector<CheckSpec> checks;
  std::vector<int> panel_frames;
};

// dir_or_yaml: a scenario directory (its scenario.yaml) or the yaml file itself.
// Why `path` cannot be read as a regular file, in a few words ("no such file", "a loop of symbolic
// links", "a folder, not a file", "permission denied", ...), or nullopt when it can.
std::optional<std::string> file_problem(const std::filesystem::path& path);
// Why `path` cannot be a folder to write into, or nullopt when it is one or can be created there.
std::optional<std::string> folder_problem(const std::filesystem::path& path);

Scenario load_scenario(const std::filesystem::path& dir_or_yaml);

// Where several scenarios are taken (suite, sweep, tune): names[i] is dirs[i]'s name. Throws
// ScenarioError naming both folders when two have one name (scenario.yaml's `name:`, else the
// folder's), or when one folder is given twice: their rows could not be told apart.
void require_distinct_names(const std::vector<std::filesystem::path>& dirs, const std::vector<std::string>& names);

// A bare SUMO configuration with built-in defaults; ego empty: "auto" (resolve_sumocfg_defaults).
Scenario scenario_from_sumocfg(const std::filesystem::path& cfg, const std::string& ego);

// One override (a scenario key, --params entry or --set). Throws ScenarioError(setting.error(what))
// on an unknown key or a value its table refuses; the scenario is unchanged then.
void apply_override(Scenario& scenario, const Setting& setting);

// scenario.parameters[name] = value, checked against the scenario's family (set_family_parameter,
// scenario_families.h); throws std::invalid_argument saying what is wrong.
void set_scenario_parameter(Scenario& scenario, const std::string& name, const std::string& value);
// Every parameter of the scenario's family that is not set yet gets the family's default.
void fill_parameter_defaults(Scenario& scenario);

// A --params FILE: a YAML mapping of `key: value` (dotted keys, or blocks as in scenario.yaml),
// in file order, each with its line. Throws ScenarioError "FILE:LINE: KEY: what" on a file that
// cannot be read, a value that is not a scalar or a key given twice.
std::vector<Setting> read_params_file(const std::filesystem::path& file);

// The one registry of every key a user can set, prefix to table: the scenario's own keys (name,
// frames, dt, sensor, sumo.*, odometry.*, sim.*), camera.* (the stereo camera's and the camera
// faults' tables), tracker.*, stereo.*, reconstruction.*, objects.*, evaluation.* and the scenario
// families' param.* (scenario_families.h). apply_override sets through it, make_stage_configs
// checks and lists through it, `pgt params` describes it.
const params::Registry<Scenario>& scenario_registry();

// Every key a user can set, with type, default, range, unit and one line of doc (the registry's).
std::vector<params::ParameterInfo> settable_parameters();

// The simulation stage's configuration for this scenario (rig offset from the camera baseline,
// odometry noise in SI units, static obstacles in radians).
sim::SimulationConfig simulation_config(const Scenario& scenario);

}  // namespace pgt::eval
