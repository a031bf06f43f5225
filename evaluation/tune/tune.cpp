#include "evaluation/tune/tune.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluation/compare/compare.h"
#include "evaluation/io/json_file.h"
#include "evaluation/io/json_numbers.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/sensor_cache/input_digest.h"
#include "evaluation/report/metrics_reader.h"
#include "evaluation/stats/summary.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using Pairs = std::vector<std::pair<std::string, std::string>>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// An infeasible trial's fitness: above any feasible objective a tuning meets, ordered by how many
// metrics were missing and then by how far the constraints were broken, so the search still has a
// slope towards feasibility (CMA-ES and NSGA-II only rank fitness values).
constexpr double kInfeasible = 1e6;


// Everything that defines the tuning, in one canonical text: its hash is the id.
std::string spec_text(const Tuning& t) {
  std::ostringstream s;
  s << "pgt-tune-2\n";
  // A scenario counts by its name and contents (scenario_input_digest), not by its path, as a
  // sweep's (sweep.cpp).
  for (std::size_t i = 0; i < t.spec.scenarios.size(); ++i)
    s << "scenario\t" << t.scenario_names.at(i) << "\t" << t.contents.at(i) << "\n";
  s << "space\t" << t.spec.space.text.size() << "\n" << t.spec.space.text << "\n";
  for (auto seed : t.spec.seeds) s << "seed\t" << seed << "\n";
  s << "frames\t" << (t.spec.frames ? std::to_string(*t.spec.frames) : "-") << "\n";
  for (const auto& set : t.spec.sets) s << "set\t" << set.key << "\t" << set.value << "\n";
  s << "population\t" << t.search.population << "\nsearch_seed\t" << t.search.seed << "\n";
  return s.str();
}

Json settings_json(const std::vector<Setting>& settings) {
  Json out = Json::array();
  for (const auto& s : settings) out.push_back(Json::array({s.key, s.value}));
  return out;
}

Json pairs_json(const Pairs& pairs) {
  Json out = Json::array();
  for (const auto& [k, v] : pairs) out.push_back(Json::array({k, v}));
  return out;
}

Pairs pairs_of(const Json& j) {
  Pairs out;
  for (const auto& kv : j) out.emplace_back(kv.at(0).get<std::string>(), kv.at(1).get<std::string>());
  return out;
}

// NaN as null in JSON; back to NaN when read.
Json number_json(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
double number_of(const Json& j) { return j.is_number() ? j.get<double>() : kNaN; }
Json numbers_json(const std::vector<double>& v) {
  Json out = Json::array();
  for (double x : v) out.push_back(number_json(x));
  return out;
}
std::vector<double> numbers_of(const Json& j) {
  std::vector<double> out;
  for (const auto& x : j) out.push_back(number_of(x));
  return out;
}

// The trial's own check that its trial.json is this trial's: the tuning, number and values.
std::string trial_key(const Tuning& tuning, const Trial& trial) {
  std::ostringstream s;
  s << tuning.id << "\n" << trial.number << "\n" << trial.generation << "\n" << trial.index << "\n";
  for (const auto& digest : tuning.contents) s << "contents\t" << digest << "\n";
  s << std::setprecision(17);
  for (double x : trial.x) s << x << "\n";
  for (const auto& [k, v] : trial.params) s << k << "\t" << v << "\n";
  return fnv1a_hex(s.str());
}

Trial search_trial(const Tuning& tuning, int generation, int index, std::vector<double> x) {
  Trial t;
  t.generation = generation;
  t.index = index;
  t.number = trial_number(tuning, generation, index);
  for (std::size_t d = 0; d < tuning.spec.space.parameters.size(); ++d) {
    const auto& p = tuning.spec.space.parameters[d];
    t.params.emplace_back(p.key, p.value_at(x.at(d)));
  }
  t.x = std::move(x);
  return t;
}

Trial baseline_trial() { return Trial{}; }

// The trial's runs as a sweep: the trial's values as one-valued parameters, its own folder.
SweepSpec trial_sweep(const Tuning& tuning, const Trial& trial) {
  SweepSpec s;
  s.scenarios = tuning.spec.scenarios;
  for (const auto& [k, v] : trial.params) s.parameters.push_back({k, {v}});
  s.seeds = tuning.spec.seeds;
  s.frames = tuning.spec.frames;
  s.sets = tuning.spec.sets;
  s.out = trial_dir(tuning, trial.number);
  return s;
}

Json result_json(const Tuning& tuning, const TrialResult& r) {
  Json medians = Json::object();
  for (const auto& [scenario, metrics] : r.medians) {
    Json m = Json::object();
    for (const auto& [k, v] : metrics) m[k] = number_json(v);
    medians[scenario] = m;
  }
  return Json{{"tune", tuning.id},
              {"key", trial_key(tuning, r.trial)},
              {"number", r.trial.number},
              {"generation", r.trial.generation},
              {"index", r.trial.index},
              {"x", r.trial.x},
              {"params", pairs_json(r.trial.params)},
              {"terms", numbers_json(r.terms)},
              {"constraints", numbers_json(r.constraints)},
              {"second", number_json(r.second)},
              {"total", number_json(r.total)},
              {"feasible", r.feasible},
              {"reason", r.reason},
              {"fitness", r.fitness},
              {"seconds", r.seconds},
              {"medians", medians}};
}

double median(const std::vector<double>& values) { return summarize(values).median; }

}  // namespace

// --- The tuning -------------------------------------------------------------------------------

Tuning make_tuning(TuneSpec spec) {
  if (spec.scenarios.empty()) throw ScenarioError("no scenario given");
  for (auto& path : spec.scenarios) {
    path = fs::absolute(path).lexically_normal();
    if (path.filename().empty()) path = path.parent_path();
  }
  spec.out = fs::absolute(spec.out).lexically_normal();
  Tuning t;
  t.scenario_names = load_tuning_scenarios(spec.space, spec.scenarios, spec.sets, spec.frames);
  require_distinct_names(spec.scenarios, t.scenario_names);
  t.search.dims = static_cast<int>(spec.space.parameters.size());
  t.search.objectives = spec.space.two_objectives() ? 2 : 1;
  t.search.population = spec.population.value_or(default_population(t.search.dims, t.search.objectives));
  t.search.seed = spec.seed;
  if (auto error = validate(t.search))
    throw ScenarioError(error->key == "population"
                            ? "--population " + std::to_string(t.search.population) + ": " + error->message
                            : spec.space.file.string() + ": " + error->text());
  if (spec.budget < t.search.population)
    throw ScenarioError("--budget " + std::to_string(spec.budget) + ": less than one generation of " +
                        std::to_string(t.search.population) + " trials");
  // As a sweep's million points (docs/limits.md): every trial is a run per scenario and seed.
  const long long runs_per_trial =
      static_cast<long long>(spec.scenarios.size()) * static_cast<long long>(std::max<std::size_t>(1, spec.seeds.size()));
  if (static_cast<long long>(spec.budget) + 1 > kMaxTuneRuns / runs_per_trial)
    throw ScenarioError("--budget " + std::to_string(spec.budget) + ": " + std::to_string(spec.budget + 1LL) +
                        " trials (the defaults' and the budget's) x " + std::to_string(runs_per_trial) +
                        " runs each is beyond the limit of " + std::to_string(kMaxTuneRuns) + " runs (docs/limits.md)");
  for (const auto& path : spec.scenarios) {
    try {
      t.contents.push_back(scenario_input_digest(load_scenario(path)));
    } catch (const std::runtime_error& e) {
      throw ScenarioError(path.string() + ": " + e.what());
    }
  }
  t.spec = std::move(spec);
  t.id = fnv1a_hex(spec_text(t));
  return t;
}

void claim_tune_folder(const Tuning& tuning) {
  const fs::path dir = tuning.spec.out;
  std::error_code error;
  fs::create_directories(dir / "trials", error);
  if (error) throw ScenarioError("--out " + dir.string() + ": cannot create: " + error.message());
  if (fs::exists(dir / "sweep.json")) throw ScenarioError(dir.string() + " holds a sweep; use another --out");
  const fs::path file = dir / "tune.json";
  if (fs::exists(file)) {
    Json stored;
    try {
      stored = read_json_file(file);
      (void)stored.at("id").get<std::string>();
    } catch (const std::exception&) {
      throw ScenarioError(file.string() + ": unreadable; remove it or use another --out");
    }
    const std::string id = stored.at("id").get<std::string>();
    if (id != tuning.id)
      throw ScenarioError(dir.string() + " holds tuning " + id + ", not this one (" + tuning.id +
                          "): other scenarios or scenario contents (scenario.yaml, a SUMO file, an include), another build of the "
                          "bench, or another space, seeds, frames, sets, population or seed; use another --out");
    if (stored.contains("budget") && whole_number<int>(stored.at("budget")) == tuning.spec.budget) return;
  }
  Json j;
  j["pgt_tune"] = 1;
  j["id"] = tuning.id;
  j["scenarios"] = Json::array();
  for (const auto& sc : tuning.spec.scenarios) j["scenarios"].push_back(sc.string());
  j["space_file"] = tuning.spec.space.file.string();
  j["space"] = tuning.spec.space.text;
  j["seeds"] = tuning.spec.seeds;
  j["frames"] = tuning.spec.frames ? Json(*tuning.spec.frames) : Json(nullptr);
  j["sets"] = settings_json(tuning.spec.sets);
  j["population"] = tuning.search.population;
  j["seed"] = tuning.search.seed;
  j["budget"] = tuning.spec.budget;
  write_text_file(file, j.dump(2) + "\n");
}

Tuning read_tuning(const fs::path& dir) {
  const fs::path file = dir / "tune.json";
  if (!fs::exists(file)) throw ScenarioError(dir.string() + ": no tune.json, not a tuning folder");
  TuneSpec spec;
  std::string id;
  try {
    const Json j = read_json_file(file);
    if (!j.is_object() || !j.contains("pgt_tune") || whole_number<int>(j.at("pgt_tune")) != 1)
      throw ScenarioError(file.string() + ": not a pgt tuning");
    id = j.at("id").get<std::string>();
    for (const auto& sc : j.at("scenarios")) spec.scenarios.emplace_back(sc.get<std::string>());
    spec.space = parse_space(j.at("space").get<std::string>(), j.at("space_file").get<std::string>());
    for (const auto& seed : j.at("seeds")) spec.seeds.push_back(require_whole_number<std::uint64_t>(seed, "seeds"));
    if (!j.at("frames").is_null()) spec.frames = require_whole_number<int>(j.at("frames"), "frames");
    for (const auto& kv : j.at("sets")) spec.sets.push_back({kv.at(0).get<std::string>(), kv.at(1).get<std::string>()});
    spec.population = require_whole_number<int>(j.at("population"), "population");
    spec.seed = require_whole_number<std::uint32_t>(j.at("seed"), "seed");
    spec.budget = require_whole_number<int>(j.at("budget"), "budget");
  } catch (const Json::exception& e) {
    throw ScenarioError(file.string() + ": not a pgt tuning (" + e.what() + ")");
  } catch (const std::out_of_range& e) {
    throw ScenarioError(file.string() + ": not a pgt tuning (" + e.what() + ")");
  } catch (const std::runtime_error& e) {
    throw ScenarioError(file.string() + ": " + e.what());
  }
  spec.out = fs::absolute(dir).lexically_normal();
  Tuning t;
  try {
    t = make_tuning(std::move(spec));
  } catch (const ScenarioError& e) {
    throw ScenarioError(file.string() + ": " + e.what());
  }
  if (t.id != id)
    throw ScenarioError(file.string() + ": its id " + id + " does not match its contents (" + t.id + "): edited or damaged");
  return t;
}

int trial_number(const Tuning& tuning, int generation, int index) {
  return 1 + (generation - 1) * tuning.search.population + index;
}

fs::path trial_dir(const Tuning& tuning, int number) { return tuning.spec.out / "trials" / std::to_string(number); }

std::optional<TrialResult> finished_trial(const Tuning& tuning, const Trial& trial) {
  const fs::path file = trial_dir(tuning, trial.number) / "trial.json";
  try {
    if (!fs::exists(file)) return std::nullopt;
    const Json j = read_json_file(file);
    if (j.at("tune").get<std::string>() != tuning.id || j.at("key").get<std::string>() != trial_key(tuning, trial))
      return std::nullopt;
    TrialResult r;
    r.trial = trial;
    r.terms = numbers_of(j.at("terms"));
    r.constraints = numbers_of(j.at("constraints"));
    r.second = number_of(j.at("second"));
    r.total = number_of(j.at("total"));
    r.feasible = j.at("feasible").get<bool>();
    r.reason = j.at("reason").get<std::string>();
    r.fitness = j.at("fitness").get<std::vector<double>>();
    r.seconds = j.at("seconds").get<double>();
    for (const auto& [scenario, metrics] : j.at("medians").items())
      for (const auto& [k, v] : metrics.items()) r.medians[scenario][k] = number_of(v);
    if (r.terms.size() != tuning.spec.space.objective.size() ||
        r.constraints.size() != tuning.spec.space.constraints.size() ||
        static_cast<int>(r.fitness.size()) != tuning.search.objectives)
      return std::nullopt;
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // half-written or foreign: not finished
  }
}

TuneState scan_tuning(const Tuning& tuning) {
  TuneState state;
  if (auto base = finished_trial(tuning, baseline_trial())) state.finished.push_back(std::move(*base));
  else state.pending.push_back(baseline_trial());
  std::vector<std::vector<Evaluated>> history;
  while (static_cast<int>(history.size()) < tuning.generations()) {
    const NextBatch batch = next_generation(tuning.search, history);
    if (batch.stopped) {
      state.stopped = true;
      break;
    }
    std::vector<Evaluated> generation;
    std::vector<Trial> unfinished;
    for (std::size_t i = 0; i < batch.x.size(); ++i) {
      Trial t = search_trial(tuning, batch.generation, static_cast<int>(i), batch.x[i]);
      if (auto r = finished_trial(tuning, t)) {
        generation.push_back({t.x, r->fitness});
        state.finished.push_back(std::move(*r));
      } else {
        unfinished.push_back(std::move(t));
      }
    }
    if (!unfinished.empty()) {
      state.generation = batch.generation;
      for (auto& t : unfinished) state.pending.push_back(std::move(t));
      break;
    }
    history.push_back(std::move(generation));
  }
  state.generations_done = static_cast<int>(history.size());
  return state;
}

// --- Judging a trial --------------------------------------------------------------------------

TrialResult judge_trial(const Tuning& tuning, const Trial& trial,
                        const std::map<std::string, std::vector<std::map<std::string, double>>>& runs,
                        const std::vector<std::string>& run_errors) {
  const TuneSpace& space = tuning.spec.space;
  TrialResult r;
  r.trial = trial;
  std::vector<std::string> missing;
  // Per scenario, the median over its seeds; absent or not finite in any seed: missing.
  auto scenario_value = [&](const std::string& scenario, const std::string& key) -> double {
    const auto it = runs.find(scenario);
    if (it == runs.end() || it->second.empty()) return kNaN;
    std::vector<double> values;
    for (const auto& metrics : it->second) {
      const auto m = metrics.find(key);
      if (m == metrics.end() || !std::isfinite(m->second)) return kNaN;
      values.push_back(m->second);
    }
    return median(values);
  };
  auto value = [&](const MetricRef& m) -> double {
    double v = 0;
    if (!m.scenario.empty()) {
      v = scenario_value(m.scenario, m.key);
    } else {
      std::vector<double> per;
      for (const auto& name : tuning.scenario_names) per.push_back(scenario_value(name, m.key));
      v = std::all_of(per.begin(), per.end(), [](double x) { return std::isfinite(x); }) ? summarize(per).mean : kNaN;
    }
    if (!std::isfinite(v)) missing.push_back(m.text);
    return v;
  };
  r.total = 0;
  for (const auto& term : space.objective) {
    r.terms.push_back(value(term.metric));
    r.total += term.weight * r.terms.back();
  }
  double violation = 0;
  std::vector<std::string> broken;
  for (const auto& c : space.constraints) {
    const double v = value(c.metric);
    r.constraints.push_back(v);
    if (!std::isfinite(v)) continue;
    auto excess = [](double by, double bound) { return by / std::max(std::abs(bound), 1e-9); };
    if (c.max && v > *c.max) {
      violation += excess(v - *c.max, *c.max);
      broken.push_back(c.metric.text + " = " + format("%g", v) + " > " + format("%g", *c.max));
    }
    if (c.min && v < *c.min) {
      violation += excess(*c.min - v, *c.min);
      broken.push_back(c.metric.text + " = " + format("%g", v) + " < " + format("%g", *c.min));
    }
  }
  if (space.second_objective) r.second = value(*space.second_objective);

  std::vector<std::string> reasons = run_errors;
  if (!missing.empty()) {
    std::string m = "missing metric";
    for (std::size_t i = 0; i < missing.size(); ++i) m += (i ? ", " : " ") + missing[i];
    reasons.push_back(m + " (absent or not a number in some run)");
  }
  for (const auto& b : broken) reasons.push_back("constraint broken: " + b);
  r.feasible = reasons.empty();
  for (std::size_t i = 0; i < reasons.size(); ++i) r.reason += (i ? "; " : "") + reasons[i];
  if (r.feasible) {
    r.fitness = {r.total};
    if (space.second_objective) r.fitness.push_back(r.second);
  } else {
    const double missing_count = static_cast<double>(missing.size() + run_errors.size());
    const double penalty = kInfeasible * (1 + missing_count) + std::min(violation, kInfeasible / 2);
    r.fitness.assign(static_cast<std::size_t>(tuning.search.objectives), penalty);
  }
  for (const auto& [scenario, list] : runs) {
    std::map<std::string, std::vector<double>> by_key;
    for (const auto& metrics : list)
      for (const auto& [k, v] : metrics) by_key[k].push_back(v);
    for (const auto& [k, values] : by_key) {
      const SampleSummary s = summarize(values);
      r.medians[scenario][k] = s.n > 0 ? s.median : kNaN;
    }
  }
  return r;
}

// --- Running a trial --------------------------------------------------------------------------

std::optional<TrialResult> run_trial(const Tuning& tuning, const Trial& trial, const TrialRunOptions& options) {
  const fs::path dir = trial_dir(tuning, trial.number);
  fs::create_directories(dir);
  fs::remove(dir / "trial.json");  // nothing of an earlier try may look judged while this one runs
  const SweepPlan plan = make_plan(trial_sweep(tuning, trial));
  claim_sweep_folder(plan);
  const auto start = std::chrono::steady_clock::now();
  std::map<int, int> exit_codes;  // failed runs
  SweepRunOptions run;
  run.exe = options.exe;
  run.jobs = options.jobs;
  run.run_args = options.run_args;
  run.on_event = [&](const PointEvent& e) {
    if (e.kind == PointEvent::Kind::failed) exit_codes[e.point->index] = e.exit_code;
    if (options.on_event) options.on_event(e);
  };
  run_sweep(plan, run);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::map<std::string, std::vector<std::map<std::string, double>>> runs;
  std::vector<std::string> errors;
  for (const auto& p : plan.points) {
    const fs::path pdir = point_dir(plan, p.index);
    const std::string where = p.scenario_name + (p.seed ? " seed " + std::to_string(*p.seed) : std::string());
    if (point_finished(plan, p)) {
      runs[p.scenario_name].push_back(read_metrics_json(pdir / "metrics.json").metrics);
      continue;
    }
    const auto code = exit_codes.find(p.index);
    // Killed (a signal, 128 + N) or never run: the trial is not judged and runs again next time.
    if (code == exit_codes.end() || code->second >= 128) return std::nullopt;
    errors.push_back(where + ": pgt run exited " + std::to_string(code->second) + " (see " +
                     (pdir / "run.log").lexically_relative(tuning.spec.out).string() + ")");
  }
  TrialResult r = judge_trial(tuning, trial, runs, errors);
  // A resumed trial's earlier runs are not timed again: the seconds are this try's.
  r.seconds = seconds;
  write_text_file(dir / "trial.json", result_json(tuning, r).dump(2) + "\n");  // last: the trial is judged
  return r;
}

// --- Plans for a Slurm array ------------------------------------------------------------------

std::string tune_plan_json(const Tuning& tuning, const TuneState& state) {
  Json j;
  j["pgt_tune_plan"] = 1;
  j["id"] = tuning.id;
  j["out"] = tuning.spec.out.string();
  j["generation"] = state.generation;
  j["count"] = state.pending.size();
  j["trials"] = Json::array();
  for (const auto& t : state.pending)
    j["trials"].push_back({{"number", t.number},
                           {"generation", t.generation},
                           {"index", t.index},
                           {"x", t.x},
                           {"params", pairs_json(t.params)}});
  return j.dump(2) + "\n";
}

TunePlan read_tune_plan(const fs::path& file) {
  Json root;
  try {
    root = read_json_file(file);
  } catch (const std::exception& e) {
    throw ScenarioError(file.string() + ": not a tuning plan (" + e.what() + ")");
  }
  TunePlan plan;
  std::string id;
  try {
    if (!root.is_object() || !root.contains("pgt_tune_plan") || whole_number<int>(root.at("pgt_tune_plan")) != 1)
      throw ScenarioError(file.string() + ": not a pgt tune plan");
    id = root.at("id").get<std::string>();
    plan.tuning = read_tuning(root.at("out").get<std::string>());
    for (const auto& t : root.at("trials")) {
      Trial trial;
      trial.number = require_whole_number<int>(t.at("number"), "number");
      trial.generation = require_whole_number<int>(t.at("generation"), "generation");
      trial.index = require_whole_number<int>(t.at("index"), "index");
      trial.x = t.at("x").get<std::vector<double>>();
      trial.params = pairs_of(t.at("params"));
      plan.trials.push_back(std::move(trial));
    }
  } catch (const Json::exception& e) {
    throw ScenarioError(file.string() + ": not a pgt tune plan (" + e.what() + ")");
  } catch (const std::out_of_range& e) {
    throw ScenarioError(file.string() + ": not a pgt tune plan (" + e.what() + ")");
  }
  if (plan.tuning.id != id)
    throw ScenarioError(file.string() + ": the plan is of tuning " + id + ", its folder holds tuning " + plan.tuning.id);
  // Each trial must be the one its number names: the same values the search gives it.
  for (const auto& t : plan.trials) {
    const bool baseline = t.number == 0 && t.generation == 0 && t.x.empty() && t.params.empty();
    bool ok = baseline;
    if (!baseline && t.generation >= 1 && t.index >= 0 && t.index < plan.tuning.search.population &&
        t.number == trial_number(plan.tuning, t.generation, t.index) &&
        static_cast<int>(t.x.size()) == plan.tuning.search.dims)
      ok = search_trial(plan.tuning, t.generation, t.index, t.x).params == t.params;
    if (!ok) throw ScenarioError(file.string() + ": trial " + std::to_string(t.number) + " is not one of this tuning's");
  }
  return plan;
}

}  // namespace pgt::eval
