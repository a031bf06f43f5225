#pragma once
// Scenario families: a scenario.yaml with `sumo: { generator: NAME }` and `parameters: {...}` has no
// SUMO files of its own; its world is laid out from the parameters at run time (pure geometry,
// below), written as SUMO plain XML into a per-run folder and built with netconvert there.
//
//   straight_path  one car on a straight road, placed by its heading in the ego frame and one point
//                  of its path (crossing, oncoming, moving away, ...); the ego stands or drives north.
//   lane_change    the ego drives north in its lane; a car in the adjacent lane changes into it ahead.
//   highway        motorway traffic at road speeds: the ego in its lane, a car ahead in that lane
//                  ("ahead"), one overtaking in the next lane to the left ("overtaker") and one
//                  oncoming beyond a median ("oncoming").
//
// Each generator declares its parameters once (scenario_families.h: name, default, range, unit, doc); the
// scenario's `parameters:` block sets that scenario's defaults and `--set param.NAME=V` overrides
// them. The world: the ego's front bumper at SUMO (0, 0) facing north at frame 0, so ego-frame x is
// east and z north (the ego frame of sim/sim_types.h); the ego is vehicle "ego", the others are named by their generator
// (straight_path and lane_change: "target"), all 4.5 x 1.8 x 1.5 m with scripted constant speeds
// (sumo.speed_profiles).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "evaluation/scenario/scenario.h"
#include "evaluation/scenario/scenario_families.h"
#include "tracker/grid/grid_geometry.h"

namespace pgt::eval {

// Where the camera observes the ground, ego frame: the grid, and the left camera's horizontal field
// of view (the wedge x/z in [tan_left, tan_right]).
struct GroundView {
  double x_min_m = -6.4, x_max_m = 6.4, z_min_m = 0, z_max_m = 40;
  double tan_left = -0.5325, tan_right = 0.5342;
  bool contains(const Eigen::Vector2d& p) const;
};
GroundView ground_view(const grid::GridGeometry& grid, const stereo::StereoCamera& camera);

// The times s (seconds) at which p + u s lies in the view, as [s_in, s_out]; nullopt when never.
// u = 0: (-inf, +inf) when p is in view.
std::optional<std::pair<double, double>> time_in_view(const GroundView& view, const Eigen::Vector2d& p,
                                                      const Eigen::Vector2d& u);

// One generated vehicle: its SUMO id, its road (a polyline, SUMO world m), where its front bumper
// departs on it (m along the road) and its constant speed.
struct GeneratedVehicle {
  std::string id;
  std::vector<Eigen::Vector2d> road;
  double depart_pos_m = 0, speed_mps = 0;
};

struct GeneratedWorld {
  std::map<std::string, std::string> parameters;  // every parameter, resolved ("auto" replaced)
  int frames = 0;                                 // the run: the vehicles' time in view plus margins
  std::vector<int> panel_frames;                  // moments worth a panel (the vehicles well in view)
  GeneratedVehicle ego;                           // id "ego"
  std::vector<GeneratedVehicle> vehicles;         // the others, in the order SUMO gets them
  // The vehicle with this id (throws std::out_of_range when there is none).
  const GeneratedVehicle& vehicle(const std::string& id) const;
};

// Lays the world out (pure). nullopt for a scenario without a generator; throws ScenarioError
// "<scenario.yaml>: param.NAME: what" for parameters that cannot make a run (a path never in view).
std::optional<GeneratedWorld> plan_generated_world(const Scenario& scenario, const grid::GridGeometry& grid);

// Writes the world's nodes, edges, routes and .sumocfg into `dir` (created), runs netconvert there
// (evaluation/io/process.h, no shell) and returns the scenario that runs them: sumocfg, ego, speed
// profiles, the resolved parameters, frames unless the scenario or --frames set them, and panel
// frames unless the scenario lists its own.
Scenario with_generated_inputs(Scenario scenario, const GeneratedWorld& world, const std::filesystem::path& dir);

// The one way a command makes a generated scenario's world: planned at construction (its
// parameters checked, nothing written: plan_generated_world on the scenario's own grid), then
// written by write() (with_generated_inputs) into the command's folder, or, for a command without
// an output folder of its own to keep the inputs in, into a fresh temporary folder that the
// destructor removes. A scenario without a generator plans nothing and write() returns it as it is.
class GeneratedInputs {
 public:
  explicit GeneratedInputs(const Scenario& scenario);  // throws ScenarioError as plan_generated_world
  ~GeneratedInputs();
  GeneratedInputs(const GeneratedInputs&) = delete;
  GeneratedInputs& operator=(const GeneratedInputs&) = delete;

  bool generated() const { return world_.has_value(); }
  // The scenario that runs the written inputs (once; a second call throws std::logic_error).
  Scenario write(const Scenario& scenario, const std::optional<std::filesystem::path>& dir = std::nullopt);

 private:
  std::optional<GeneratedWorld> world_;
  std::filesystem::path temporary_;  // removed by the destructor
  bool written_ = false;
};

}  // namespace pgt::eval
