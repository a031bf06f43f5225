#pragma once
// One scenario end to end with every output of docs/outputs.md, shared by `pgt run` and
// `pgt suite`. May use every room below it (pipeline, metrics, report, io). Writes nothing to
// the terminal itself: progress, notes and warnings go to the caller's callbacks (RunOptions)
// and into the RunRecord (warnings).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/metrics/run_record.h"
#include "evaluation/scenario/scenario.h"

namespace pgt::eval {

struct RunOptions {
  std::filesystem::path out;
  std::optional<int> frames;                                 // --frames
  std::optional<std::uint64_t> seed;                         // --seed (default: the scenario's sumo.seed)
  std::vector<Setting> sets;                                 // --params entries, then --set, in order
  // After each frame, a one-line progress text ("NAME: frame K/N, F frames/s, T left"), and an
  // empty text once the last frame is done; none when empty.
  std::function<void(const std::string&)> progress;
  bool report = true;                                        // plots, panels, video, report.html
  // Sensor replay (evaluation/sensor_cache/sensor_cache.h): record the stages before the tracker once
  // per key and replay them. Folder: cache_dir (--cache), else $PGT_CACHE_DIR, else
  // <parent of out>/.pgt-cache. cache false (--no-cache): run them live and write no cache.
  bool cache = true;
  std::optional<std::filesystem::path> cache_dir;
  // One-line notes for the user (whether the run replayed or recorded, and the key; each warning,
  // prefixed "warning: ", as also returned in RunRecord::warnings); none when empty.
  std::function<void(const std::string&)> note;
};

// The sensor cache folder a run with these options uses.
std::filesystem::path sensor_cache_dir(const RunOptions& options);

// Runs the pipeline and writes metrics.json, frames.csv, plots, panels, the video and
// report.html into options.out. Files are written into a staging folder first and moved in at
// the end, metrics.json last, so a run that fails part-way leaves nothing that looks complete.
// Throws ScenarioError for bad input (exit 2) and std::exception for faults.
RunRecord run_scenario(Scenario scenario, const RunOptions& options);

// No check failed unexpectedly (an expected failure, `expect_fail`, does not count).
bool all_checks_pass(const RunRecord& record);

// The closing table of a run: key metrics and every check, one per line.
std::string summary_table(const RunRecord& record);

}  // namespace pgt::eval
