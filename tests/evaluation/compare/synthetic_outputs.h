#pragma once
// Small synthetic suite and sweep output folders for the compare tests, written with nlohmann-json
// in the layouts `pgt suite` and `pgt sweep` write (no pipeline runs).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace pgt::eval::testing {

using nlohmann::json;
using Values = std::vector<std::optional<double>>;  // one per seed; nullopt: the run lacked it

struct SyntheticScenario {
  std::string name;
  std::map<std::string, Values> metrics;  // flattened keys
  std::vector<std::string> checks;        // metrics its checks name
};

inline void write_json(const std::filesystem::path& file, const json& j) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file) << j.dump(2) << "\n";
}

inline json value_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

// The multi-seed summary.json: per scenario its runs, the per-metric aggregate with values in seed
// order, and the checks.
inline void write_suite(const std::filesystem::path& dir, const std::vector<std::uint64_t>& seeds,
                        const std::vector<SyntheticScenario>& scenarios) {
  json s = {{"pass", true}, {"seeds", seeds}, {"scenarios", json::array()}};
  for (const auto& sc : scenarios) {
    json runs = json::array(), metrics = json::object(), checks = json::array();
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      json m = json::object();
      for (const auto& [key, values] : sc.metrics)
        if (values.at(k)) m[key] = *values[k];
      runs.push_back({{"seed", seeds[k]}, {"status", "pass"}, {"dir", sc.name + "/seed_" + std::to_string(seeds[k])},
                      {"metrics", m}});
    }
    for (const auto& [key, values] : sc.metrics) {
      json vs = json::array();
      int n = 0;
      for (const auto& v : values) {
        vs.push_back(value_json(v));
        n += v.has_value();
      }
      metrics[key] = {{"n", n}, {"values", vs}};
    }
    for (const auto& c : sc.checks) checks.push_back({{"metric", c}, {"max", 1.0}, {"over", "median"}, {"pass", true}});
    s["scenarios"].push_back({{"name", sc.name}, {"status", "pass"}, {"runs", runs}, {"metrics", metrics}, {"checks", checks}});
  }
  write_json(dir / "summary.json", s);
}

// metrics.json as `pgt run` writes it: nested by dotted keys, objects.<id>.<field> with the id whole.
inline json metrics_json(const std::string& scenario, std::uint64_t seed, const std::map<std::string, double>& flat,
                         const std::vector<std::string>& checks) {
  json j = {{"scenario", scenario}, {"seed", seed}};
  for (const auto& [key, value] : flat) {
    std::vector<std::string> parts;
    if (key.rfind("objects.", 0) == 0) {
      const auto last = key.rfind('.');
      parts = {"objects", key.substr(8, last - 8), key.substr(last + 1)};
    } else {
      std::size_t start = 0;
      for (auto dot = key.find('.'); dot != std::string::npos; start = dot + 1, dot = key.find('.', start))
        parts.push_back(key.substr(start, dot - start));
      parts.push_back(key.substr(start));
    }
    json* node = &j;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) node = &(*node)[parts[i]];
    (*node)[parts.back()] = value;
  }
  if (!j.contains("frames")) j["frames"] = 100;
  j["checks"] = json::array();
  for (const auto& c : checks) {
    const auto it = flat.find(c);
    j["checks"].push_back({{"metric", c}, {"value", it == flat.end() ? json(nullptr) : json(it->second)}, {"max", 1.0},
                           {"pass", true}});
  }
  return j;
}

// The current one-seed layout: summary.json with name/status/seconds/frames/timing_ms_total/checks per
// scenario, and each scenario's values in DIR/<name>/metrics.json (the first value of each metric).
inline void write_one_seed_suite(const std::filesystem::path& dir, std::uint64_t seed,
                                 const std::vector<SyntheticScenario>& scenarios) {
  json s = {{"pass", true}, {"scenarios", json::array()}};
  for (const auto& sc : scenarios) {
    std::map<std::string, double> flat;
    for (const auto& [key, values] : sc.metrics)
      if (values.at(0)) flat[key] = *values[0];
    const json m = metrics_json(sc.name, seed, flat, sc.checks);
    write_json(dir / sc.name / "metrics.json", m);
    s["scenarios"].push_back({{"name", sc.name}, {"status", "pass"}, {"seconds", 1.5}, {"frames", m["frames"]},
                              {"timing_ms_total", nullptr}, {"checks", m["checks"]}});
  }
  write_json(dir / "summary.json", s);
}

struct SyntheticPoint {
  std::string scenario;
  std::vector<std::pair<std::string, std::string>> params;
  std::uint64_t seed = 1;
  std::map<std::string, double> metrics;
  std::vector<std::string> checks;
  bool finished = true;  // point.json written
};

// sweep.json (id, points) and points/<i>/{metrics.json, point.json}.
inline void write_sweep(const std::filesystem::path& dir, const std::string& id, const std::vector<SyntheticPoint>& points) {
  json plan = {{"pgt_sweep_plan", 1}, {"id", id}, {"out", dir.string()}, {"points", json::array()}};
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    plan["points"].push_back({{"index", i}, {"scenario", p.scenario}, {"params", p.params}, {"seed", p.seed}});
    const auto pd = dir / "points" / std::to_string(i);
    write_json(pd / "metrics.json", metrics_json(p.scenario, p.seed, p.metrics, p.checks));
    if (p.finished) write_json(pd / "point.json", {{"sweep", id}, {"index", i}, {"exit_code", 0}});
  }
  plan["count"] = points.size();
  write_json(dir / "sweep.json", plan);
}

}  // namespace pgt::eval::testing
