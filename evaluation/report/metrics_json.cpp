#include "evaluation/report/metrics_json.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "evaluation/report/report.h"

namespace pgt::eval {
namespace {

using Json = nlohmann::ordered_json;

// "objects.<id>.<metric>" -> {objects, id, metric} (the id may contain dots); any other key
// splits at every dot.
std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  const std::string objects = "objects.";
  if (key.compare(0, objects.size(), objects) == 0) {
    const auto last = key.rfind('.');
    if (last > objects.size()) {
      parts = {"objects", key.substr(objects.size(), last - objects.size()), key.substr(last + 1)};
    } else {
      parts = {"objects", key.substr(objects.size())};
    }
  } else {
    std::size_t start = 0;
    while (true) {
      const auto dot = key.find('.', start);
      parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
  }
  for (const auto& p : parts) {
    if (p.empty()) throw std::runtime_error("metrics.json: metric key '" + key + "' has an empty segment");
  }
  return parts;
}

}  // namespace

nlohmann::ordered_json json_value(double value) {
  if (!std::isfinite(value)) return nullptr;
  if (std::abs(value) < 1e15 && value == std::floor(value)) return static_cast<std::int64_t>(value);  // -0 too
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);  // 6 significant digits, as the reports print them
  return std::strtod(buf, nullptr);
}

nlohmann::ordered_json metrics_json(const RunRecord& record) {
  Json metrics = Json::object();
  for (const auto& [key, value] : record.metrics) {  // sorted, so every level comes out sorted
    if (key == "scenario" || key == "frames" || key == "seed" || key == "checks" || key.rfind("checks.", 0) == 0 ||
        key == "warnings" || key.rfind("warnings.", 0) == 0)
      throw std::runtime_error("metrics.json: metric key '" + key + "' clashes with a reserved top-level key");
    Json* node = &metrics;
    const auto parts = split_key(key);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      Json& child = (*node)[parts[i]];
      if (!child.is_null() && !child.is_object())
        throw std::runtime_error("metrics.json: metric key '" + key + "' extends a key that has a value");
      if (child.is_null()) child = Json::object();
      node = &child;
    }
    if (node->contains(parts.back()))
      throw std::runtime_error("metrics.json: metric key '" + key + "' is also a prefix of other keys");
    (*node)[parts.back()] = json_value(value);
  }
  Json j;
  j["scenario"] = record.scenario;
  j["frames"] = record.frames;
  j["seed"] = record.seed;
  for (auto& [name, child] : metrics.items()) j[name] = child;
  Json checks = Json::array();
  for (const CheckResult& c : record.checks) {
    Json check{{"metric", c.metric}, {"value", c.value ? json_value(*c.value) : Json(nullptr)}};
    if (c.min) check["min"] = json_value(*c.min);
    if (c.max) check["max"] = json_value(*c.max);
    check["pass"] = c.pass;
    if (c.expect_fail) check["expect_fail"] = *c.expect_fail;
    check["status"] = c.status();
    checks.push_back(check);
  }
  j["checks"] = checks;
  j["warnings"] = record.warnings;
  return j;
}

std::string metrics_json_text(const RunRecord& record) { return metrics_json(record).dump(2) + "\n"; }

void write_metrics_json(const RunRecord& record, const std::filesystem::path& file) {
  write_text_file(file, metrics_json_text(record));
}

}  // namespace pgt::eval
