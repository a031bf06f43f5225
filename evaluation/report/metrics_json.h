#pragma once
// metrics.json (docs/outputs.md, "metrics.json keys"): the run's flattened metrics as nested JSON objects,
// with the scenario, frame count and seed first and the check results last.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "evaluation/metrics/run_record.h"

namespace pgt::eval {

// The metrics.json text. Layout: "scenario", "frames", "seed", then the metrics nested by
// their dotted keys in sorted order ("timing_ms.sim" -> {"timing_ms": {"sim": ...}}), then
// "checks": [{metric, value, min|max, pass, expect_fail?, status}]. Keys under "objects." nest as objects -> id ->
// metric, the id being everything between the first and the last dot (SUMO ids may contain
// dots). NaN and infinities are written as null; numbers with 6 significant digits, integral
// values as integers. Throws std::runtime_error when a key is both a value and a prefix of
// another key, or a key has an empty segment.
std::string metrics_json_text(const RunRecord& record);

// Writes metrics_json_text to `file` through `file`.tmp and a rename. Throws
// std::runtime_error naming the file when it cannot be written.
void write_metrics_json(const RunRecord& record, const std::filesystem::path& file);

// A metric value as metrics.json holds it: null for NaN/inf, integral values (|v| < 1e15) as
// integers, others rounded to 6 significant digits.
nlohmann::ordered_json json_value(double value);

// The document metrics_json_text writes (nlohmann-json, so every string is escaped by the library).
nlohmann::ordered_json metrics_json(const RunRecord& record);

}  // namespace pgt::eval
