#include "evaluation/sweep/sweep.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluation/io/json_file.h"
#include "evaluation/io/json_numbers.h"
#include "evaluation/io/process.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/metrics/metrics.h"
#include "evaluation/sensor_cache/input_digest.h"
#include "evaluation/pipeline/pipeline.h"
#include "evaluation/scenario/scenario.h"
#include "evaluation/report/metrics_reader.h"
#include "evaluation/sweep/sweep_report.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
using Pairs = std::vector<std::pair<std::string, std::string>>;
using Json = nlohmann::ordered_json;

// --- Small helpers ----------------------------------------------------------------------------

Json pairs_json(const Pairs& pairs) {
  Json out = Json::array();
  for (const auto& [k, v] : pairs) out.push_back(Json::array({k, v}));
  return out;
}

// The fixed settings as [key, value] pairs: where each came from mattered only while planning.
Json settings_json(const std::vector<Setting>& settings) {
  Json out = Json::array();
  for (const auto& s : settings) out.push_back(Json::array({s.key, s.value}));
  return out;
}

template <typename T>
Json optional_json(const std::optional<T>& v) {
  return v ? Json(*v) : Json(nullptr);
}
template <typename T>
std::string optional_text(const std::optional<T>& v) {
  return v ? std::to_string(*v) : "null";
}

std::uint64_t parse_u64(const std::string& text, const std::string& what) {
  std::string why;
  const auto value = params::parse_value<std::uint64_t>(text, why);
  if (!value) throw ScenarioError(what + ": " + why);
  return *value;
}

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string::size_type start = 0;
  while (true) {
    const auto end = text.find(sep, start);
    parts.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) return parts;
    start = end + 1;
  }
}

// Everything that defines the sweep, in one canonical text: its hash is the sweep id. A scenario
// counts by its name (what the rows carry) and its contents (scenario_input_digest: scenario.yaml,
// every SUMO file it reads, the bench's build), not by the path it was given by: the same scenario
// moved, or given as a relative or an absolute path, is the same sweep; an edited one is another.
std::string spec_text(const SweepSpec& spec, const std::vector<std::string>& names,
                      const std::map<std::string, std::string>& contents) {
  std::ostringstream s;
  s << "pgt-sweep-2\n";
  for (std::size_t i = 0; i < spec.scenarios.size(); ++i)
    s << "scenario\t" << names.at(i) << "\t" << contents.at(spec.scenarios[i].string()) << "\n";
  for (const auto& p : spec.parameters) {
    s << "param\t" << p.key;
    for (const auto& v : p.values) s << "\t" << v;
    s << "\n";
  }
  for (auto seed : spec.seeds) s << "seed\t" << seed << "\n";
  s << "frames\t" << (spec.frames ? std::to_string(*spec.frames) : "-") << "\n";
  for (const auto& set : spec.sets) s << "set\t" << set.key << "\t" << set.value << "\n";
  return s.str();
}

// What a point's point.json must name for its results to count as this point's.
std::string point_key(const SweepPlan& plan, const SweepPoint& p) {
  std::ostringstream s;
  s << plan.id << "\n" << p.index << "\n" << p.scenario_name << "\n";
  const auto contents = plan.contents.find(p.scenario.string());
  s << "contents\t" << (contents == plan.contents.end() ? "-" : contents->second) << "\n";
  for (const auto& [k, v] : p.params) s << k << "\t" << v << "\n";
  s << "seed\t" << optional_text(p.seed) << "\nframes\t" << optional_text(plan.spec.frames) << "\n";
  for (const auto& set : plan.spec.sets) s << "set\t" << set.key << "\t" << set.value << "\n";
  return fnv1a_hex(s.str());
}

// A point's metrics.json as the merge uses it: the flattened metrics, each check's metric and
// whether it counts as passed, the seed.
struct PointMetrics {
  std::map<std::string, double> values;
  std::vector<std::pair<std::string, bool>> checks;  // metric, pass
  std::uint64_t seed = 0;
};

std::optional<PointMetrics> read_point_metrics(const fs::path& file) {
  try {
    if (!fs::exists(file)) return std::nullopt;
    MetricsFile m = read_metrics_json(file);
    if (!m.checks || !m.seed) return std::nullopt;
    PointMetrics p;
    p.seed = *m.seed;
    p.values = std::move(m.metrics);
    // An expected failure (expect_fail) does not fail the point.
    for (const MetricsCheck& c : *m.checks) p.checks.emplace_back(c.metric, c.pass || c.status == "xfail");
    return p;
  } catch (const std::exception&) {
    return std::nullopt;  // unreadable or half-written: not finished
  }
}

}  // namespace

// --- Parsing ----------------------------------------------------------------------------------

SweepParameter parse_sweep_parameter(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw ScenarioError("--param expects KEY=V1,V2,..., got '" + text + "'");
  SweepParameter p;
  p.key = text.substr(0, eq);
  const std::string list = text.substr(eq + 1);
  if (list.empty()) throw ScenarioError("--param " + p.key + ": empty list of values");
  std::set<std::string> seen;
  for (const auto& v : split(list, ',')) {
    if (v.empty()) throw ScenarioError("--param " + p.key + ": empty value in '" + list + "'");
    if (!seen.insert(v).second) throw ScenarioError("--param " + p.key + ": value '" + v + "' given twice");
    p.values.push_back(v);
  }
  return p;
}

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  if (text.empty()) throw ScenarioError("--seeds: empty list");
  std::vector<std::uint64_t> seeds;
  std::set<std::uint64_t> seen;
  for (const auto& part : split(text, ',')) {
    const auto dash = part.find('-');
    std::uint64_t a = 0, b = 0;
    if (dash == std::string::npos) {
      a = b = parse_u64(part, "--seeds");
    } else {
      a = parse_u64(part.substr(0, dash), "--seeds");
      b = parse_u64(part.substr(dash + 1), "--seeds");
      if (a > b) throw ScenarioError("--seeds: range '" + part + "' runs backwards");
      if (b - a >= 100000) throw ScenarioError("--seeds: range '" + part + "' is too long");
    }
    for (std::uint64_t s = a; s <= b; ++s)
      if (!seen.insert(s).second) throw ScenarioError("--seeds: seed " + std::to_string(s) + " given twice");
      else seeds.push_back(s);
  }
  return seeds;
}

// --- The plan ---------------------------------------------------------------------------------

SweepPlan make_plan(SweepSpec spec) {
  if (spec.scenarios.empty()) throw ScenarioError("no scenario given");
  std::set<std::string> keys;
  for (const auto& p : spec.parameters) {
    if (p.values.empty()) throw ScenarioError("--param " + p.key + ": empty list of values");
    if (!keys.insert(p.key).second) throw ScenarioError("--param " + p.key + ": given twice");
  }
  SweepPlan plan;
  // Every scenario and every value through the path `pgt run` takes, before anything runs.
  std::vector<std::string> names;
  for (auto& path : spec.scenarios) {
    path = fs::absolute(path).lexically_normal();
    if (path.filename().empty()) path = path.parent_path();
    Scenario base = load_scenario(path);
    for (const auto& set : spec.sets) apply_override(base, set);
    if (spec.frames) base.frames = *spec.frames;
    require_known_metrics(base.checks);
    const std::uint64_t seed = spec.seeds.empty() ? static_cast<std::uint64_t>(base.sumo_seed) : spec.seeds.front();
    make_stage_configs(base, seed);
    for (const auto& p : spec.parameters) {
      for (const auto& v : p.values) {
        Scenario s = base;
        apply_override(s, Setting{p.key, v, "--param"});
        try {
          make_stage_configs(s, seed);
        } catch (const ScenarioError& e) {
          throw ScenarioError("--param " + p.key + "=" + v + ": " + e.what());
        }
      }
    }
    names.push_back(base.name);
    try {
      plan.contents[path.string()] = scenario_input_digest(base);
    } catch (const std::runtime_error& e) {
      throw ScenarioError(path.string() + ": " + e.what());
    }
  }
  require_distinct_names(spec.scenarios, names);  // points, rows and compare keys carry the name alone
  spec.out = fs::absolute(spec.out).lexically_normal();
  plan.id = fnv1a_hex(spec_text(spec, names, plan.contents));

  // The Cartesian product: scenarios outermost, then the parameters in order, seeds innermost.
  // Counted with a bound at each product (64 parameters of two values each wrapped to 0 points).
  constexpr std::size_t kMaxPoints = 1000000;
  std::size_t combos = 1;
  const std::size_t seeds = std::max<std::size_t>(1, spec.seeds.size());
  auto too_many = [&] { throw ScenarioError("the sweep has more than a million points (docs/limits.md)"); };
  for (const auto& p : spec.parameters) {
    if (p.values.size() > kMaxPoints / combos) too_many();
    combos *= p.values.size();
  }
  if (seeds > kMaxPoints / combos || spec.scenarios.size() > kMaxPoints / (combos * seeds)) too_many();
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    for (std::size_t c = 0; c < combos; ++c) {
      Pairs params;
      std::size_t rest = c;
      std::vector<std::size_t> digits(spec.parameters.size());
      for (std::size_t k = spec.parameters.size(); k-- > 0;) {
        digits[k] = rest % spec.parameters[k].values.size();
        rest /= spec.parameters[k].values.size();
      }
      for (std::size_t k = 0; k < spec.parameters.size(); ++k)
        params.emplace_back(spec.parameters[k].key, spec.parameters[k].values[digits[k]]);
      for (std::size_t k = 0; k < seeds; ++k) {
        SweepPoint point;
        point.index = static_cast<int>(plan.points.size());
        point.scenario = spec.scenarios[s];
        point.scenario_name = names[s];
        point.params = params;
        if (!spec.seeds.empty()) point.seed = spec.seeds[k];
        plan.points.push_back(std::move(point));
      }
    }
  }
  plan.spec = std::move(spec);
  return plan;
}

std::string plan_json(const SweepPlan& plan) {
  const SweepSpec& s = plan.spec;
  Json j;
  j["pgt_sweep_plan"] = 1;
  j["id"] = plan.id;
  j["out"] = s.out.string();
  j["scenarios"] = Json::array();
  for (const auto& sc : s.scenarios) j["scenarios"].push_back(sc.string());
  j["parameters"] = Json::array();
  for (const auto& p : s.parameters) j["parameters"].push_back({{"key", p.key}, {"values", p.values}});
  j["seeds"] = s.seeds;
  j["frames"] = optional_json(s.frames);
  j["sets"] = settings_json(s.sets);
  j["count"] = plan.points.size();
  j["points"] = Json::array();
  for (const auto& p : plan.points)
    j["points"].push_back(
        {{"index", p.index}, {"scenario", p.scenario_name}, {"params", pairs_json(p.params)}, {"seed", optional_json(p.seed)}});
  return j.dump(2) + "\n";
}

SweepPlan read_plan(const fs::path& file, const fs::path& out) {
  Json root;
  try {
    root = read_json_file(file);
  } catch (const Json::parse_error& e) {
    throw ScenarioError(file.string() + ": not a sweep plan (" + e.what() + ")");
  } catch (const std::exception&) {
    throw ScenarioError(file.string() + ": cannot read the plan");
  }
  SweepSpec spec;
  std::string id;
  try {
    if (!root.is_object() || !root.contains("pgt_sweep_plan") || whole_number<int>(root.at("pgt_sweep_plan")) != 1)
      throw ScenarioError(file.string() + ": not a pgt sweep plan");
    id = root.at("id").get<std::string>();
    spec.out = out.empty() ? fs::path(root.at("out").get<std::string>()) : out;
    for (const auto& sc : root.at("scenarios")) spec.scenarios.emplace_back(sc.get<std::string>());
    for (const auto& p : root.at("parameters"))
      spec.parameters.push_back({p.at("key").get<std::string>(), p.at("values").get<std::vector<std::string>>()});
    // Whole numbers only (io/json_numbers.h; fuzz_sweep_plan found "seeds": [8.9e111]).
    for (const auto& seed : root.at("seeds")) spec.seeds.push_back(require_whole_number<std::uint64_t>(seed, "seeds"));
    if (!root.at("frames").is_null()) spec.frames = require_whole_number<int>(root.at("frames"), "frames");
    for (const auto& kv : root.at("sets")) spec.sets.push_back({kv.at(0).get<std::string>(), kv.at(1).get<std::string>()});
  } catch (const Json::exception& e) {
    throw ScenarioError(file.string() + ": not a pgt sweep plan (" + e.what() + ")");
  } catch (const std::out_of_range& e) {
    throw ScenarioError(file.string() + ": not a pgt sweep plan (" + e.what() + ")");
  }
  SweepPlan plan;
  try {
    plan = make_plan(spec);
  } catch (const ScenarioError& e) {
    throw ScenarioError(file.string() + ": " + e.what());
  }
  if (plan.id != id)
    throw ScenarioError(file.string() + ": the plan's id " + id + " does not match what it reads now (" + plan.id +
                        "): the plan, a scenario's files or the bench's build changed since it was made");
  return plan;
}

void claim_sweep_folder(const SweepPlan& plan) {
  const fs::path dir = plan.spec.out;
  std::error_code error;
  fs::create_directories(dir / "points", error);
  if (error) throw ScenarioError("--out " + dir.string() + ": cannot create: " + error.message());
  const fs::path file = dir / "sweep.json";
  if (fs::exists(file)) {
    std::string id;
    try {
      id = read_json_file(file).at("id").get<std::string>();
    } catch (const std::exception&) {
      throw ScenarioError(file.string() + ": unreadable; remove it or use another --out");
    }
    if (id != plan.id)
      throw ScenarioError(dir.string() + " holds sweep " + id + ", not this plan's " + plan.id +
                          ": other scenarios or scenario contents (scenario.yaml, a SUMO file, an include), another "
                          "build of the bench, or other parameters, seeds, frames or sets; use another --out");
    return;
  }
  write_text_file(file, plan_json(plan));
}

fs::path point_dir(const SweepPlan& plan, int index) { return plan.spec.out / "points" / std::to_string(index); }

std::optional<int> point_exit_code(const SweepPlan& plan, const SweepPoint& point) {
  const fs::path dir = point_dir(plan, point.index);
  try {
    if (!fs::exists(dir / "point.json") || !read_point_metrics(dir / "metrics.json")) return std::nullopt;
    const Json p = read_json_file(dir / "point.json");
    const int code = require_whole_number<int>(p.at("exit_code"), "exit_code");
    if (p.at("sweep").get<std::string>() != plan.id || p.at("key").get<std::string>() != point_key(plan, point) ||
        (code != 0 && code != 1))
      return std::nullopt;
    return code;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

bool point_finished(const SweepPlan& plan, const SweepPoint& point) { return point_exit_code(plan, point).has_value(); }

// --- Running ----------------------------------------------------------------------------------

namespace {

pid_t start_point(const SweepPlan& plan, const SweepPoint& point, const fs::path& exe,
                  const std::vector<std::string>& run_args) {
  const fs::path dir = point_dir(plan, point.index);
  fs::create_directories(dir);
  // Nothing of an earlier try may look finished while this one runs.
  fs::remove(dir / "point.json");
  fs::remove(dir / "failed.json");
  std::vector<std::string> args = {exe.string(), "run", point.scenario.string(), "--no-report", "--out", dir.string()};
  if (plan.spec.frames) args.insert(args.end(), {"--frames", std::to_string(*plan.spec.frames)});
  if (point.seed) args.insert(args.end(), {"--seed", std::to_string(*point.seed)});
  for (const auto& set : plan.spec.sets) args.insert(args.end(), {"--set", set.key + "=" + set.value});
  for (const auto& [k, v] : point.params) args.insert(args.end(), {"--set", k + "=" + v});
  args.insert(args.end(), run_args.begin(), run_args.end());
  const pid_t pid = spawn_process({args, dir / "run.log", dir / "run.log"});
  return pid;
}

// Records how the child ended; true when the point finished (exit 0 or 1 with its metrics).
bool finish_point(const SweepPlan& plan, const SweepPoint& point, int exit_code, double seconds) {
  const fs::path dir = point_dir(plan, point.index);
  const bool ran = (exit_code == 0 || exit_code == 1) && read_point_metrics(dir / "metrics.json").has_value();
  const Json j{{"sweep", plan.id},
                {"key", point_key(plan, point)},
                {"index", point.index},
                {"scenario", point.scenario.string()},
                {"params", pairs_json(point.params)},
                {"seed", optional_json(point.seed)},
                {"frames", optional_json(plan.spec.frames)},
                {"sets", settings_json(plan.spec.sets)},
                {"exit_code", exit_code},
                {"seconds", seconds}};
  // point.json last: until it is there, the folder is not a finished point.
  write_text_file(dir / (ran ? "point.json" : "failed.json"), j.dump(2) + "\n");
  return ran;
}

}  // namespace

SweepRunSummary run_sweep(const SweepPlan& plan, const SweepRunOptions& options, const std::vector<int>& indices) {
  if (!fs::exists(options.exe)) throw std::runtime_error(options.exe.string() + ": no such program to run the points");
  SweepRunSummary summary;
  std::vector<const SweepPoint*> todo;
  const int total = static_cast<int>(indices.empty() ? plan.points.size() : indices.size());
  int done = 0;
  auto emit = [&](PointEvent::Kind kind, const SweepPoint* p, int code, double seconds, int running) {
    if (!options.on_event) return;
    PointEvent e;
    e.kind = kind;
    e.point = p;
    e.exit_code = code;
    e.seconds = seconds;
    e.done = done;
    e.failed = summary.failed;
    e.running = running;
    e.total = total;
    options.on_event(e);
  };
  auto consider = [&](const SweepPoint& p) {
    if (point_finished(plan, p)) {
      ++summary.skipped;
      ++done;
      emit(PointEvent::Kind::skipped, &p, 0, 0, 0);
    } else {
      todo.push_back(&p);
    }
  };
  if (indices.empty())
    for (const auto& p : plan.points) consider(p);
  else
    for (int i : indices) {
      if (i < 0 || i >= static_cast<int>(plan.points.size()))
        throw ScenarioError("point " + std::to_string(i) + " out of range 0-" + std::to_string(plan.points.size() - 1));
      consider(plan.points[i]);
    }

  int running = 0;
  auto start = [&](std::size_t i) {
    const pid_t pid = start_point(plan, *todo[i], options.exe, options.run_args);
    emit(PointEvent::Kind::started, todo[i], 0, 0, ++running);
    return pid;
  };
  auto finished = [&](std::size_t i, int code, double seconds, int still_running) {
    running = still_running;
    ++done;
    const SweepPoint* p = todo[i];
    if (finish_point(plan, *p, code, seconds)) {
      ++summary.ran;
      emit(PointEvent::Kind::finished, p, code, seconds, running);
    } else {
      ++summary.failed;
      summary.failed_points.push_back(p->index);
      emit(PointEvent::Kind::failed, p, code, seconds, running);
    }
  };
  run_parallel(todo.size(), options.jobs, start, finished);
  return summary;
}

// --- Merging ----------------------------------------------------------------------------------

MergeSummary merge_sweep(const fs::path& dir) {
  const fs::path plan_file = dir / "sweep.json";
  if (!fs::exists(plan_file)) throw ScenarioError(dir.string() + ": no sweep.json, not a sweep folder");
  const SweepPlan plan = read_plan(plan_file, fs::absolute(dir).lexically_normal());
  MergeSummary summary;
  summary.points = static_cast<int>(plan.points.size());
  std::vector<SweepRow> rows;
  std::vector<std::string> scenarios;
  for (const auto& p : plan.points) {
    if (std::find(scenarios.begin(), scenarios.end(), p.scenario_name) == scenarios.end())
      scenarios.push_back(p.scenario_name);
    std::optional<PointMetrics> m;
    if (point_finished(plan, p)) m = read_point_metrics(point_dir(plan, p.index) / "metrics.json");
    if (!m) {
      summary.unfinished.push_back(p.index);
      continue;
    }
    SweepRow r;
    r.point = &p;
    r.values = std::move(m->values);
    r.checks = std::move(m->checks);
    r.seed = m->seed;
    for (const auto& [metric, pass] : r.checks) r.pass = r.pass && pass;
    summary.checks_pass = summary.checks_pass && r.pass;
    rows.push_back(std::move(r));
  }
  summary.finished = static_cast<int>(rows.size());
  const SweepReportFiles files = write_sweep_report(plan, rows, scenarios, summary.unfinished);
  summary.csv = files.csv;
  summary.markdown = files.markdown;
  summary.report = files.report;
  return summary;
}

}  // namespace pgt::eval
