#pragma once
// From pipeline frames to the bench's numbers (docs/outputs.md): ground-truth cells from the
// rendered depth and actor ids, per-object speed and orientation series (grid and cuboid),
// grid metrics, timings, and the scenario's checks.
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "evaluation/pipeline/pipeline.h"
#include "evaluation/metrics/run_record.h"
#include "evaluation/metrics/track_matching.h"
#include "params/parameter_error.h"

namespace pgt::eval {

// Which actor (by sim key) each grid cell shows, from the left camera's depth and id images:
// every pixel of an actor is reprojected to the ego frame and votes for its cell. 0: no actor.
struct TruthCells {
  std::vector<int> key;         // per cell
  std::map<int, int> cell_count;  // per actor key: cells it owns
};
TruthCells truth_cells(const render::StereoFrame& images, const stereo::StereoCamera& camera,
                       const grid::GridGeometry& geometry);

// Bird's-eye overlap area of two convex polygons (counter-clockwise or clockwise), m^2.
double convex_overlap_area(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b);

// A check that names no metric the bench computes: key "checks", message "unknown metric 'M'";
// nullopt when the bench computes it (object ids are checked after the run against the actors seen).
std::optional<params::ParameterError> validate(const CheckSpec& check);
// The boundary for a scenario's checks (pgt run, suite, sweep): throws ScenarioError (exit 2)
// "scenario.yaml:LINE: checks: unknown metric 'M'" for the first check validate() refuses.
void require_known_metrics(const std::vector<CheckSpec>& checks);

class MetricsAccumulator {
 public:
  MetricsAccumulator(const StageConfigs& configs, std::string scenario_name);

  void add(const FrameOutput& frame);
  // Summarises everything into the record's metrics and evaluates the checks.
  RunRecord finish(const std::vector<CheckSpec>& checks);

 private:
  struct Counts {
    double velocity_sq_error = 0, nees = 0;
    long velocity_cells = 0, nees_cells = 0;
    long dynamic_truth = 0, dynamic_hit = 0, static_truth = 0, static_false = 0;
    long truth_occupied = 0, estimated_occupied = 0, both_occupied = 0;  // visible-only truth
    long footprint_truth_occupied = 0, footprint_both_occupied = 0;      // footprint truth
    long pair_frames = 0, pairs_separated = 0, pairs_separated_no_motion = 0;
  };
  StageConfigs configs_;
  RunRecord record_;
  Counts counts_;
  TrackTally track_tally_;
  std::map<std::string, int> last_track_of_actor_;  // actor id -> the track matched to it in the previous frame
  std::map<std::string, std::pair<long, long>> static_tally_;    // id -> (occupied cells, labelled static)
  std::map<std::string, std::pair<long, long>> dynamic_tally_;   // id -> (occupied cells while moving, labelled dynamic)
  std::map<std::string, std::array<double, 4>> quality_sums_;   // band -> measured, matched, reference, matched
  std::unique_ptr<stereo::StereoFrontEnd> ideal_;                // reference grid for measurement.*
  int index_ = 0;
};

}  // namespace pgt::eval
