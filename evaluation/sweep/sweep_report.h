#pragma once
// What a user reads of a sweep: sweep.csv, the trade-off plots (gnuplot), sweep.md and report.html,
// written from the finished points' metrics (docs/outputs.md, "pgt sweep"). sweep.cpp plans, runs
// and reads the points (metrics.json through report/metrics_reader.h); this room only writes.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/sweep/sweep.h"

namespace pgt::eval {

// One finished point as the report reads it.
struct SweepRow {
  const SweepPoint* point = nullptr;
  std::map<std::string, double> values;              // its metrics.json, flattened (finite values)
  std::vector<std::pair<std::string, bool>> checks;  // metric, passed (an expected failure counts as passed)
  std::uint64_t seed = 0;
  bool pass = true;                                  // every check passed
  std::optional<double> value(const std::string& key) const;  // nullopt: absent or not finite
};

struct SweepReportFiles {
  std::filesystem::path csv, report;
  std::filesystem::path markdown;  // empty when no parameter is swept
};

// Into plan.spec.out: sweep.csv (one row per finished point), plots/tradeoff_<scenario>_<metric>.png,
// sweep.md (per scenario, a column per value of the first swept parameter) and report.html (the
// plan, the seed paper's model against the journal's when both are swept, the plots embedded).
// `scenarios`: the scenarios' names in plan order; `unfinished`: the points without results.
// Throws std::runtime_error when gnuplot is missing or fails.
SweepReportFiles write_sweep_report(const SweepPlan& plan, const std::vector<SweepRow>& rows,
                                    const std::vector<std::string>& scenarios, const std::vector<int>& unfinished);

}  // namespace pgt::eval
