#include "evaluation/report/metrics_reader.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "evaluation/io/json_file.h"
#include "evaluation/io/json_numbers.h"

namespace pgt::eval {
namespace {

using Json = nlohmann::json;

// The rule for values: a finite number, else absent (null, NaN, an infinity, anything else).
std::optional<double> finite_number(const Json& v) {
  if (!v.is_number()) return std::nullopt;
  const double x = v.get<double>();
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}

void flatten(const Json& node, const std::string& prefix, std::map<std::string, double>& out) {
  for (const auto& [name, value] : node.items()) {
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    if (value.is_object()) flatten(value, key, out);
    else if (const auto x = finite_number(value)) out[key] = *x;
  }
}

MetricsFile from_document(const Json& root) {
  if (!root.is_object()) throw MetricsJsonError("not a metrics.json (not a JSON object)");
  MetricsFile m;
  try {
    for (const auto& [name, value] : root.items()) {
      if (name == "scenario") {
        if (value.is_string()) m.scenario = value.get<std::string>();
      } else if (name == "seed") {
        m.seed = whole_number<std::uint64_t>(value);
      } else if (name == "checks") {
        if (value.is_null()) continue;
        m.checks.emplace();
        for (const Json& c : value.get_ref<const Json::array_t&>()) {
          MetricsCheck check;
          check.metric = c.at("metric").get<std::string>();
          if (c.contains("value")) check.value = finite_number(c.at("value"));
          check.pass = c.at("pass").get<bool>();
          check.status = c.value("status", std::string());
          m.checks->push_back(std::move(check));
        }
      } else if (name == "warnings") {
        if (value.is_array())
          for (const Json& w : value)
            if (w.is_string()) m.warnings.push_back(w.get<std::string>());
      } else if (value.is_object()) {
        flatten(value, name, m.metrics);
      } else if (const auto x = finite_number(value)) {
        m.metrics[name] = *x;
      }
    }
  } catch (const Json::exception& e) {
    throw MetricsJsonError(std::string("not a metrics.json (") + e.what() + ")");
  }
  return m;
}

}  // namespace

MetricsFile parse_metrics_json(const std::string& text) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::exception& e) {  // a parse error, or a number beyond double's range
    throw MetricsJsonError(std::string("not valid JSON (") + e.what() + ")");
  }
  return from_document(root);
}

MetricsFile read_metrics_json(const std::filesystem::path& file) {
  Json root;
  try {
    root = read_json_file<Json>(file);
  } catch (const Json::exception& e) {
    throw MetricsJsonError(file.string() + ": not valid JSON (" + e.what() + ")");
  } catch (const std::runtime_error& e) {
    throw MetricsJsonError(e.what());
  }
  try {
    return from_document(root);
  } catch (const MetricsJsonError& e) {
    throw MetricsJsonError(file.string() + ": " + e.what());
  }
}

}  // namespace pgt::eval
