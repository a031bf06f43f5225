#include "evaluation/compare/metric_directions.h"

namespace pgt::eval {

const std::vector<MetricDirection>& metric_directions() {
  using B = Better;
  static const std::vector<MetricDirection> table = [] {
    std::vector<MetricDirection> t = {
        // Top level and per-run bookkeeping.
        {"", "frames", B::none, 0, "frames simulated: set by the scenario, not a quality"},
        // timing_ms.*: median wall time per frame of each stage.
        {"timing_ms", "sim", B::lower, 0, "ms per frame, SUMO step"},
        {"timing_ms", "render", B::lower, 0, "ms per frame, rendering"},
        {"timing_ms", "stereo", B::lower, 0, "ms per frame, stereo matching"},
        {"timing_ms", "measurement", B::lower, 0, "ms per frame, measurement grid"},
        {"timing_ms", "tracking", B::lower, 0, "ms per frame, particle tracker"},
        {"timing_ms", "reconstruction", B::lower, 0, "ms per frame, cuboid reconstruction"},
        {"timing_ms", "objects", B::lower, 0, "ms per frame, object tracks"},
        {"timing_ms", "total", B::lower, 0, "ms per frame, all stages"},
        // tracks.*: the object layer against the moving truth objects (CLEAR MOT, IDF1).
        {"tracks", "mota", B::higher, 0, "1 - (misses + false tracks + id switches) / truth detections"},
        {"tracks", "motp_m", B::lower, 0, "centre distance of matched track and truth, m"},
        {"tracks", "idf1", B::higher, 0, "identity F1 of truth and track identities"},
        {"tracks", "false_tracks_per_frame", B::lower, 0, "moving tracks that stand for no actor, per frame"},
        {"tracks", "missed_fraction", B::lower, 0, "moving truth detections without a track"},
        {"tracks", "id_switches", B::lower, 0, "frames whose track differs from the last one, all moving objects"},
        // particles.*: a cost that buys accuracy; neither way is better by itself.
        {"particles", "mean", B::none, 0, "particle count, a budget not a quality"},
        {"particles", "max", B::none, 0, "particle count, a budget not a quality"},
        // grid.*
        {"grid", "velocity_rmse_mps", B::lower, 0, "cell velocity error, m/s"},
        {"grid", "nees_mean", B::target, 2, "NEES of 2-D cell velocities: consistent when its mean is 2 (chi^2, 2 dof)"},
        {"grid", "dynamic_tpr", B::higher, 0, "moving cells labelled dynamic"},
        {"grid", "dynamic_fpr", B::lower, 0, "static cells labelled dynamic"},
        {"grid", "occupancy_precision", B::higher, 0, "occupied estimates that are occupied in truth"},
        {"grid", "occupancy_recall", B::higher, 0, "truth-occupied cells estimated occupied"},
        {"grid", "occupancy_precision_visible", B::higher, 0, "occupied estimates on cells the camera sees occupied"},
        {"grid", "occupancy_recall_visible", B::higher, 0, "cells the camera sees occupied estimated occupied"},
        // reconstruction.*: close pairs (paper Fig. 13-14)
        {"reconstruction", "close_pair_frames", B::none, 0, "frames with a close pair: set by the scenario's truth"},
        {"reconstruction", "close_pairs_separated", B::higher, 0, "close pairs given two cuboids"},
        {"reconstruction", "close_pairs_separated_no_motion", B::higher, 0,
         "close pairs given two cuboids with motion off in labelling"},
    };
    // measurement.*: stereo against the ideal sensor, per distance band of metrics.cpp.
    for (const char* band : {"0_10m", "10_20m", "20_40m"}) {
      const std::string b = band;
      t.push_back({"measurement", "precision_" + b, B::higher, 0, "measured cells the ideal sensor also measures"});
      t.push_back({"measurement", "recall_" + b, B::higher, 0, "ideal-sensor cells the stereo also measures"});
      t.push_back({"measurement", "measured_cells_" + b, B::none, 0, "a count, not a quality"});
      t.push_back({"measurement", "reference_cells_" + b, B::none, 0, "a count set by the scene"});
    }
    // objects.<id>.*
    const std::vector<MetricDirection> objects = {
        {"", "speed_lag_frames", B::lower, 0, "frames until the grid speed is within 2 km/h for 10 frames"},
        {"", "speed_mae_kmh", B::lower, 0, "speed error after the lag, km/h"},
        {"", "speed_mae_cuboid_kmh", B::lower, 0, "cuboid speed error after the lag, km/h"},
        {"", "speed_mae_all_kmh", B::lower, 0, "speed error over every visible frame, km/h"},
        {"", "speed_converge_frames", B::lower, 0, "frames until speed and orientation converge"},
        {"", "orientation_truth_deg", B::none, 0, "ground truth, not an estimate"},
        {"", "orientation_motion_mean_deg", B::none, 0, "has a target (the truth orientation), not a direction"},
        {"", "orientation_motion_std_deg", B::lower, 0, "spread of the motion orientation error, deg"},
        {"", "orientation_motion_mae_deg", B::lower, 0, "motion orientation error, deg"},
        {"", "orientation_geometry_mean_deg", B::none, 0, "has a target (the truth orientation), not a direction"},
        {"", "orientation_geometry_std_deg", B::lower, 0, "spread of the geometry orientation error, deg"},
        {"", "frames_visible", B::none, 0, "frames the ideal sensor sees it: set by the scene"},
        {"", "frames_associated", B::higher, 0, "visible frames with an associated cuboid"},
        {"", "static_label_fraction", B::higher, 0, "its occupied cells labelled static (a static object)"},
        {"", "dynamic_label_fraction", B::higher, 0, "its occupied cells labelled dynamic (a moving object)"},
        // objects.<id>.track.*: the same readings from its object track.
        {"track", "speed_lag_frames", B::lower, 0, "frames until the track speed is within 2 km/h for 10 frames"},
        {"track", "speed_mae_kmh", B::lower, 0, "track speed error after the lag, km/h"},
        {"track", "speed_mae_all_kmh", B::lower, 0, "track speed error over every visible frame from the second, km/h"},
        {"track", "speed_converge_frames", B::lower, 0, "frames until the track's speed and orientation converge"},
        {"track", "orientation_mae_deg", B::lower, 0, "track motion orientation error after convergence, deg"},
        {"track", "id_switches", B::lower, 0, "changes of its track"},
        {"track", "fragments", B::lower, 0, "times its tracking resumed after a gap"},
        {"track", "frames_tracked", B::higher, 0, "visible frames with a track"},
    };
    for (auto o : objects) {
      o.group = o.group == "track" ? "objects.track" : "objects";
      t.push_back(std::move(o));
    }
    return t;
  }();
  return table;
}

std::optional<MetricDirection> direction_of(const std::string& metric) {
  const auto dot = metric.rfind('.');
  std::string group = dot == std::string::npos ? "" : metric.substr(0, dot);
  const std::string leaf = dot == std::string::npos ? metric : metric.substr(dot + 1);
  // objects.<id>.<field>: the id (everything between the first and the last dot) is not part of the key.
  const std::string track = ".track";
  if (group.rfind("objects.", 0) == 0 && group.size() > 8 + track.size() &&
      group.compare(group.size() - track.size(), track.size(), track) == 0)
    group = "objects.track";
  else if (group.rfind("objects.", 0) == 0 && group.size() > 8) group = "objects";
  else if (group == "objects") return std::nullopt;  // objects.<field> without an id
  for (const auto& d : metric_directions())
    if (d.group == group && d.leaf == leaf) return d;
  return std::nullopt;
}

std::string to_string(Better better) {
  switch (better) {
    case Better::lower: return "lower";
    case Better::higher: return "higher";
    case Better::target: return "target";
    case Better::none: return "none";
  }
  return "none";
}

}  // namespace pgt::eval
