#pragma once
// metrics.json read back: the one reader of what metrics_json.h writes, used by `pgt suite`,
// `sweep`, `compare` and `tune` (docs/outputs.md, "metrics.json keys"). Its own small target
// (eval_metrics_reader: nlohmann-json and eval_io only), so a room that reads runs' results does
// not link the stages that produce them.
//
// One flattening: every number under the document's root back to its dotted key
// ({"timing_ms": {"sim": 4}} -> timing_ms.sim, objects -> "<id>.track" -> field ->
// objects.<id>.track.field), `frames` included; the run's identity (`scenario`, `seed`) and its
// lists (`checks`, `warnings`) are not metrics. One rule for non-finite values: the writer puts
// null for NaN and infinities (json_value), and the reader takes null, or any number that is not
// finite, as absent.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pgt::eval {

// A metrics.json that cannot be read as one; the message names the file where one was read.
class MetricsJsonError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MetricsCheck {
  std::string metric;
  std::optional<double> value;  // absent: the run had no finite value
  bool pass = false;
  std::string status;           // pass | fail | xfail | xpass; empty in files older than status
};

struct MetricsFile {
  std::string scenario;                            // empty when absent
  std::optional<std::uint64_t> seed;               // absent, or not a whole number in range
  std::map<std::string, double> metrics;           // flattened dotted keys, finite values only
  std::optional<std::vector<MetricsCheck>> checks;  // absent (or null): no check list
  std::vector<std::string> warnings;
};

// The document in `text`. Throws MetricsJsonError "not valid JSON (...)" or "not a metrics.json
// (...)" (not an object; checks not a list; a check without a metric or a boolean pass).
MetricsFile parse_metrics_json(const std::string& text);

// The same for a file: "FILE: cannot read", "FILE: not valid JSON (...)", "FILE: not a
// metrics.json (...)".
MetricsFile read_metrics_json(const std::filesystem::path& file);

}  // namespace pgt::eval
