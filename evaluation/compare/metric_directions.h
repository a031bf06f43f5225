#pragma once
// THE one place that declares which way each metric of the bench is better, for `pgt compare`.
// A metric's entry is found by its group and its leaf name (the part after the last dot):
//   objects.<id>.<field>  -> group "objects", leaf <field> (the id may itself contain dots);
//   grid.dynamic_fpr      -> group "grid", leaf "dynamic_fpr";  frames -> group "", leaf "frames".
// A metric with no entry gets no verdict ("n/a"); nothing is guessed from a name at run time.
// Adding a metric to evaluation/metrics/metrics.cpp: add its line to the table in
// metric_directions.cpp.
#include <optional>
#include <string>
#include <vector>

namespace pgt::eval {

enum class Better {
  lower,     // smaller is better (errors, lags, false positives, milliseconds)
  higher,    // larger is better (rates of correct answers, precision, recall)
  target,    // closer to MetricDirection::target is better: judged on |x - target|, lower
  none,      // no better direction (counts, truth, estimates with a per-object target): difference only
};

struct MetricDirection {
  std::string group;   // "objects", "grid", "timing_ms", ... or "" for a top-level key
  std::string leaf;    // the part after the last dot
  Better better = Better::none;
  double target = 0;   // for Better::target
  std::string why;     // one line
};

// Every declared metric, in the order of metrics.cpp.
const std::vector<MetricDirection>& metric_directions();

// The entry of a flattened metric key; nullopt when the table has none.
std::optional<MetricDirection> direction_of(const std::string& metric);

// "lower", "higher", "target", "none".
std::string to_string(Better better);

}  // namespace pgt::eval
