#include "evaluation/sweep/sweep.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "evaluation/io/json_file.h"
#include "evaluation/io/json_numbers.h"
#include "evaluation/io/process.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/metrics/metrics.h"
#include "evaluation/pipeline/input_digest.h"
#include "evaluation/pipeline/pipeline.h"
#include "evaluation/pipeline/scenario.h"
#include "evaluation/report/metrics_reader.h"
#include "evaluation/report/report.h"
#include "evaluation/stats/summary.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
using Pairs = std::vector<std::pair<std::string, std::string>>;
using Json = nlohmann::ordered_json;

// Grid metrics every scenario has; with the check metrics they are the sweep's accuracy metrics.
const char* const kGridMetrics[] = {"grid.velocity_rmse_mps",     "grid.dynamic_tpr",       "grid.dynamic_fpr",
                                    "grid.occupancy_precision",   "grid.occupancy_recall",  "grid.nees_mean"};
const char* const kTimings[] = {"timing_ms.sim",         "timing_ms.render",         "timing_ms.stereo",
                                "timing_ms.measurement", "timing_ms.tracking",       "timing_ms.reconstruction",
                                "timing_ms.total"};
// The x axis of the trade-off plots: the tracker's own step (the part N_C and the model change).
const char* const kTimeAxis = "timing_ms.tracking";

// --- Small helpers ----------------------------------------------------------------------------


std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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

// Everything that defines the sweep, in one canonical text: its hash is the sweep id.
std::string spec_text(const SweepSpec& spec) {
  std::ostringstream s;
  s << "pgt-sweep-1\n";
  for (const auto& sc : spec.scenarios) s << "scenario\t" << sc.string() << "\n";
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
  s << plan.id << "\n" << p.index << "\n" << p.scenario.string() << "\n";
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

std::string number_text(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

// Mean ± sample standard deviation (n) of a sweep cell (stats/summary.h).
std::string stats_text(const SampleSummary& s) {
  if (s.n == 0) return "-";
  std::ostringstream o;
  o << std::setprecision(4) << s.mean;
  if (s.n > 1) o << " &plusmn; " << std::setprecision(2) << s.std;
  o << " <small>(" << s.n << ")</small>";
  return o.str();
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
    validate_check_metrics(base.checks);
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
  plan.id = fnv1a_hex(spec_text(spec));

  // The Cartesian product: scenarios outermost, then the parameters in order, seeds innermost.
  std::size_t combos = 1;
  for (const auto& p : spec.parameters) combos *= p.values.size();
  const std::size_t seeds = std::max<std::size_t>(1, spec.seeds.size());
  if (combos * seeds * spec.scenarios.size() > 1000000) throw ScenarioError("the sweep has more than a million points");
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
    throw ScenarioError(file.string() + ": the plan's id " + id + " does not match its contents (" + plan.id +
                        "): edited or damaged");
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
                          " (a plan from another sweep; use its own folder)");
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

namespace {

struct Row {
  const SweepPoint* point = nullptr;
  PointMetrics metrics;
  bool pass = true;
  std::optional<double> value(const std::string& key) const {
    const auto it = metrics.values.find(key);
    if (it == metrics.values.end() || !std::isfinite(it->second)) return std::nullopt;
    return it->second;
  }
};

bool is_timing(const std::string& metric) { return metric.rfind("timing_ms.", 0) == 0; }

// The accuracy metrics of one scenario (its check metrics, then the grid's), or of all when
// scenario is empty.
std::vector<std::string> accuracy_metrics(const std::vector<Row>& rows, const std::string& scenario) {
  std::set<std::string> checks;
  for (const auto& r : rows)
    if (scenario.empty() || r.point->scenario_name == scenario)
      for (const auto& [metric, pass] : r.metrics.checks)
        if (!is_timing(metric)) checks.insert(metric);
  std::vector<std::string> out(checks.begin(), checks.end());
  for (const char* g : kGridMetrics)
    if (!checks.count(g)) out.push_back(g);
  return out;
}

std::string sweep_csv(const SweepPlan& plan, const std::vector<Row>& rows) {
  const auto metrics = accuracy_metrics(rows, "");
  std::ostringstream c;
  c << "point,scenario";
  for (const auto& p : plan.spec.parameters) c << "," << csv_field(p.key);
  c << ",seed,checks_passed,checks_total";
  for (const auto& m : metrics) c << "," << csv_field(m);
  c << ",particles.mean,particles.max";
  for (const char* t : kTimings) c << "," << t;
  c << "\n";
  for (const auto& r : rows) {
    int passed = 0;
    for (const auto& [metric, pass] : r.metrics.checks) passed += pass ? 1 : 0;
    c << r.point->index << "," << csv_field(r.point->scenario_name);
    for (const auto& [k, v] : r.point->params) c << "," << csv_field(v);
    c << "," << r.metrics.seed << "," << passed << "," << r.metrics.checks.size();
    auto cell = [&](const std::string& key) {
      const auto v = r.value(key);
      c << "," << (v ? number_text(*v) : "");
    };
    for (const auto& m : metrics) cell(m);
    cell("particles.mean");
    cell("particles.max");
    for (const char* t : kTimings) cell(t);
    c << "\n";
  }
  return c.str();
}

// Rows of one scenario grouped by the value of parameter `key`, in the parameter's order.
std::vector<std::pair<std::string, std::vector<const Row*>>> group_by(const std::vector<Row>& rows,
                                                                       const std::string& scenario,
                                                                       const SweepParameter& param) {
  std::vector<std::pair<std::string, std::vector<const Row*>>> groups;
  for (const auto& v : param.values) {
    std::vector<const Row*> members;
    for (const auto& r : rows) {
      if (r.point->scenario_name != scenario) continue;
      for (const auto& [k, value] : r.point->params)
        if (k == param.key && value == v) members.push_back(&r);
    }
    groups.emplace_back(v, std::move(members));
  }
  return groups;
}

std::vector<double> values_of(const std::vector<const Row*>& rows, const std::string& key) {
  std::vector<double> out;
  for (const Row* r : rows)
    if (const auto v = r->value(key)) out.push_back(*v);
  return out;
}

struct Figure {
  std::string scenario, metric;
  fs::path png;                        // final, in DIR/plots
  std::vector<fs::path> data;          // one per curve
  std::vector<std::string> titles;
};


// The trade-off plots: for each scenario and accuracy metric, y = the metric, x = tracker ms per
// frame, one curve per parameter through its values (mean, error bars one standard deviation
// over the seeds and the other parameters' values), each point labelled with its value.
std::vector<Figure> write_tradeoff_plots(const SweepPlan& plan, const std::vector<Row>& rows, const fs::path& dir,
                                         const std::vector<std::string>& scenarios) {
  std::vector<SweepParameter> curves = plan.spec.parameters;
  if (curves.empty()) curves.push_back({"", {""}});  // seeds only: one point per scenario
  const fs::path work = dir / (".plots-partial-" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  fs::create_directories(dir / "plots");
  std::vector<Figure> figures;
  std::ostringstream script;
  script << "set terminal " << gnuplot_terminal(760, 440) << "\nset grid\nset key outside right top\nset datafile missing 'NaN'\n";
  int file_index = 0;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    for (const auto& metric : accuracy_metrics(rows, scenarios[s])) {
      Figure f;
      f.scenario = scenarios[s];
      f.metric = metric;
      for (const auto& param : curves) {
        std::ostringstream data;
        int points = 0;
        const auto groups = param.key.empty()
                                ? std::vector<std::pair<std::string, std::vector<const Row*>>>{{"", {}}}
                                : group_by(rows, scenarios[s], param);
        for (auto [value, members] : groups) {
          if (param.key.empty())
            for (const auto& r : rows)
              if (r.point->scenario_name == scenarios[s]) members.push_back(&r);
          std::vector<const Row*> with_value;
          for (const Row* r : members)
            if (r->value(metric) && r->value(kTimeAxis)) with_value.push_back(r);
          if (with_value.empty()) continue;
          const SampleSummary x = summarize(values_of(with_value, kTimeAxis)), y = summarize(values_of(with_value, metric));
          data << x.mean << "\t" << x.std << "\t" << y.mean << "\t" << y.std << "\t\"" << value << "\"\n";
          ++points;
        }
        if (points == 0) continue;
        const fs::path file = work / ("curve_" + std::to_string(file_index++) + ".dat");
        write_text_file(file, data.str());
        f.data.push_back(file);
        f.titles.push_back(param.key.empty() ? "all points" : param.key);
      }
      if (f.data.empty()) continue;
      // One name from two inputs: bounded as a whole (a 250-byte scenario name and a metric key).
      f.png = dir / "plots" / (safe_file_name("tradeoff_" + sanitize_id(scenarios[s]) + "_" + sanitize_id(metric)) + ".png");
      script << "set output " << gp_quote(f.png.filename().string()) << "\n"
             << "set title " << gp_quote(scenarios[s] + ": " + metric) << "\n"
             << "set xlabel " << gp_quote(std::string(kTimeAxis) + " (median ms per frame)") << "\n"
             << "set ylabel " << gp_quote(metric) << "\nplot ";
      for (std::size_t k = 0; k < f.data.size(); ++k) {
        const std::string q = gp_quote(f.data[k].filename().string());
        const int lc = static_cast<int>(k) + 1;
        script << (k ? ", \\\n     " : "") << q << " using 1:3:2:4 with xyerrorbars lc " << lc << " pt 7 title "
               << gp_quote(f.titles[k]) << ", " << q << " using 1:3 with lines lc " << lc << " notitle, " << q
               << " using 1:3:(stringcolumn(5)) with labels offset char 1,0.8 tc lt " << lc << " notitle";
      }
      script << "\nunset output\n";
      figures.push_back(std::move(f));
    }
  }
  if (!figures.empty()) {
    const fs::path script_file = work / "tradeoff.gp", log = work / "gnuplot.log";
    write_text_file(script_file, script.str());
    int code = 127;
    try {
      code = wait_process(spawn_process({{"gnuplot", script_file.filename().string()}, {}, fs::absolute(log), work}));
    } catch (const std::exception&) {
      // not found on PATH: code stays 127
    }
    if (code != 0) {
      std::string detail = read_text(log);
      if (detail.size() > 300) detail.resize(300);
      std::replace(detail.begin(), detail.end(), '\n', ' ');
      fs::remove_all(work);
      throw std::runtime_error(dir.string() + ": gnuplot " +
                               (code == 127 ? std::string("not found on PATH (install gnuplot)")
                                            : "failed (exit " + std::to_string(code) + "): " + detail));
    }
    for (const auto& f : figures) {
      if (!fs::exists(work / f.png.filename())) {
        fs::remove_all(work);
        throw std::runtime_error(f.png.string() + ": gnuplot wrote no image");
      }
      fs::rename(work / f.png.filename(), f.png);
    }
  }
  fs::remove_all(work);
  return figures;
}

const SweepParameter* model_parameter(const SweepPlan& plan) {
  for (const auto& p : plan.spec.parameters) {
    if (p.key != "tracker.model") continue;
    const bool seed = std::find(p.values.begin(), p.values.end(), "seed") != p.values.end();
    const bool journal = std::find(p.values.begin(), p.values.end(), "journal") != p.values.end();
    if (seed && journal) return &p;
  }
  return nullptr;
}

// sweep.md: per scenario, one column per value of the first swept parameter (e.g. the three
// tracker models), each cell the median and range over that value's points (seeds and the other
// parameters' values); rows: the checks' metrics, the grid's, the check pass rate, tracking time.
std::string sweep_markdown(const SweepPlan& plan, const std::vector<Row>& rows, const std::vector<std::string>& scenarios) {
  std::ostringstream md;
  const SweepParameter& first = plan.spec.parameters.front();
  auto cell = [](const std::vector<double>& v) -> std::string {
    const SampleSummary s = summarize(v);
    if (s.n == 0) return "-";
    std::string text = number_text(s.median);
    if (s.n > 1 && s.min != s.max) text += " (" + number_text(s.min) + "–" + number_text(s.max) + ")";
    return text;
  };
  md << "# Sweep " << plan.id << ": " << first.key << "\n\nEach cell: median (min–max) over the points with that value ("
     << (plan.spec.seeds.empty() ? std::string("each scenario's seed") : std::to_string(plan.spec.seeds.size()) + " seeds")
     << (plan.spec.parameters.size() > 1 ? ", and the other swept parameters' values" : "") << ").\n";
  for (const auto& scenario : scenarios) {
    const auto groups = group_by(rows, scenario, first);
    md << "\n## " << scenario << "\n\n| metric |";
    for (const auto& [value, members] : groups) md << " " << value << " |";
    md << "\n|---|";
    for (std::size_t k = 0; k < groups.size(); ++k) md << "---:|";
    md << "\n";
    auto line = [&](const std::string& name, const std::function<std::vector<double>(const std::vector<const Row*>&)>& of) {
      md << "| `" << name << "` |";
      for (const auto& [value, members] : groups) md << " " << cell(of(members)) << " |";
      md << "\n";
    };
    line("checks passed (fraction)", [](const std::vector<const Row*>& members) {
      std::vector<double> out;
      for (const Row* r : members) out.push_back(r->pass ? 1.0 : 0.0);
      return out;
    });
    for (const auto& metric : accuracy_metrics(rows, scenario))
      line(metric, [&](const std::vector<const Row*>& members) { return values_of(members, metric); });
    line(kTimeAxis, [&](const std::vector<const Row*>& members) { return values_of(members, kTimeAxis); });
  }
  return md.str();
}

std::string report_html(const SweepPlan& plan, const std::vector<Row>& rows, const std::vector<std::string>& scenarios,
                        const std::vector<Figure>& figures, const std::vector<int>& unfinished) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>pgt sweep " << plan.id << "</title>\n<style>"
    << "body{font-family:sans-serif;margin:2em;max-width:1600px}table{border-collapse:collapse;margin:1em 0}"
    << "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}td.l,th.l{text-align:left}"
    << ".fig{display:inline-block;margin:4px}.bad{color:#b00}</style></head><body>\n";
  h << "<h1>Parameter sweep " << plan.id << "</h1>\n<p>" << plan.points.size() << " points, " << rows.size()
    << " finished";
  if (!unfinished.empty()) {
    h << ", <span class=\"bad\">" << unfinished.size() << " not finished (failed or not run yet): ";
    for (std::size_t i = 0; i < unfinished.size() && i < 50; ++i) h << (i ? ", " : "") << unfinished[i];
    if (unfinished.size() > 50) h << ", ...";
    h << "</span>";
  }
  h << ".</p>\n<table><tr><th class=\"l\">scenarios</th><td class=\"l\">";
  for (std::size_t i = 0; i < plan.spec.scenarios.size(); ++i)
    h << (i ? ", " : "") << html_escape(plan.spec.scenarios[i].string());
  h << "</td></tr>\n";
  for (const auto& p : plan.spec.parameters) {
    h << "<tr><th class=\"l\">" << html_escape(p.key) << "</th><td class=\"l\">";
    for (std::size_t i = 0; i < p.values.size(); ++i) h << (i ? ", " : "") << html_escape(p.values[i]);
    h << "</td></tr>\n";
  }
  h << "<tr><th class=\"l\">seeds</th><td class=\"l\">";
  if (plan.spec.seeds.empty()) h << "each scenario's sumo.seed";
  for (std::size_t i = 0; i < plan.spec.seeds.size(); ++i) h << (i ? ", " : "") << plan.spec.seeds[i];
  h << "</td></tr>\n<tr><th class=\"l\">frames</th><td class=\"l\">"
    << (plan.spec.frames ? std::to_string(*plan.spec.frames) : std::string("each scenario's")) << "</td></tr>\n";
  for (const auto& set : plan.spec.sets)
    h << "<tr><th class=\"l\">--set</th><td class=\"l\">" << html_escape(set.key + "=" + set.value) << "</td></tr>\n";
  h << "</table>\n<p>Every row of the data is in <a href=\"sweep.csv\">sweep.csv</a>; each point's own outputs are in "
       "points/&lt;index&gt;/.</p>\n";

  // The seed paper's model against the journal's (occlusion, distance cue, particle age).
  h << "<h2>Seed paper model against journal model</h2>\n";
  if (const SweepParameter* model = model_parameter(plan)) {
    h << "<p>Mean &plusmn; standard deviation (number of points) over the seeds and the other parameters' values.</p>\n";
    for (const auto& scenario : scenarios) {
      const auto groups = group_by(rows, scenario, *model);
      std::vector<const Row*> seed_rows, journal_rows;
      for (const auto& [value, members] : groups) {
        if (value == "seed") seed_rows = members;
        if (value == "journal") journal_rows = members;
      }
      h << "<h3>" << html_escape(scenario) << "</h3>\n<table><tr><th class=\"l\">metric</th><th>seed</th><th>journal</th>"
        << "<th>journal &minus; seed</th></tr>\n";
      auto line = [&](const std::string& name, const std::vector<double>& a, const std::vector<double>& b) {
        const SampleSummary sa = summarize(a), sb = summarize(b);
        h << "<tr><td class=\"l\">" << html_escape(name) << "</td><td>" << stats_text(sa) << "</td><td>"
          << stats_text(sb) << "</td><td>" << (sa.n && sb.n ? number_text(sb.mean - sa.mean) : "-") << "</td></tr>\n";
      };
      auto pass_fraction = [](const std::vector<const Row*>& members) {
        std::vector<double> out;
        for (const Row* r : members) out.push_back(r->pass ? 1.0 : 0.0);
        return out;
      };
      line("all checks pass (fraction)", pass_fraction(seed_rows), pass_fraction(journal_rows));
      for (const auto& metric : accuracy_metrics(rows, scenario))
        line(metric, values_of(seed_rows, metric), values_of(journal_rows, metric));
      line("particles.mean", values_of(seed_rows, "particles.mean"), values_of(journal_rows, "particles.mean"));
      for (const char* t : kTimings) line(t, values_of(seed_rows, t), values_of(journal_rows, t));
      h << "</table>\n";
    }
  } else {
    h << "<p>Not in this sweep: add <code>--param tracker.model=seed,journal</code> to compare the two models.</p>\n";
  }

  h << "<h2>Accuracy against time</h2>\n<p>Each metric against the tracker's median ms per frame (" << kTimeAxis
    << "); one curve per parameter through its values (labels), error bars one standard deviation over the seeds and "
       "the other parameters' values.</p>\n";
  for (const auto& scenario : scenarios) {
    h << "<h3>" << html_escape(scenario) << "</h3>\n";
    for (const auto& f : figures)
      if (f.scenario == scenario)
        h << "<div class=\"fig\"><img alt=\"" << html_escape(f.metric) << "\" src=\"data:image/png;base64,"
          << base64(read_text(f.png)) << "\"></div>\n";
  }
  h << "</body></html>\n";
  return h.str();
}

}  // namespace

MergeSummary merge_sweep(const fs::path& dir) {
  const fs::path plan_file = dir / "sweep.json";
  if (!fs::exists(plan_file)) throw ScenarioError(dir.string() + ": no sweep.json, not a sweep folder");
  const SweepPlan plan = read_plan(plan_file, fs::absolute(dir).lexically_normal());
  MergeSummary summary;
  summary.points = static_cast<int>(plan.points.size());
  std::vector<Row> rows;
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
    Row r;
    r.point = &p;
    r.metrics = std::move(*m);
    for (const auto& [metric, pass] : r.metrics.checks) r.pass = r.pass && pass;
    summary.checks_pass = summary.checks_pass && r.pass;
    rows.push_back(std::move(r));
  }
  summary.finished = static_cast<int>(rows.size());
  summary.csv = plan.spec.out / "sweep.csv";
  write_text_file(summary.csv, sweep_csv(plan, rows));
  const auto figures = write_tradeoff_plots(plan, rows, plan.spec.out, scenarios);
  if (!plan.spec.parameters.empty()) {
    summary.markdown = plan.spec.out / "sweep.md";
    write_text_file(summary.markdown, sweep_markdown(plan, rows, scenarios));
  }
  summary.report = plan.spec.out / "report.html";
  write_text_file(summary.report, report_html(plan, rows, scenarios, figures, summary.unfinished));
  return summary;
}

}  // namespace pgt::eval
