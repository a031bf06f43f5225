#include "evaluation/suite/suite.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluation/io/process.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/metrics/metrics.h"
#include "evaluation/report/metrics_reader.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

bool within(const CheckSpec& c, double v) { return (!c.min || v >= *c.min) && (!c.max || v <= *c.max); }

// How far past its bounds a value lies, in the bound's units (negative: inside, by that margin).
double excess(const CheckSpec& c, double v) {
  double e = -std::numeric_limits<double>::infinity();
  if (c.min) e = std::max(e, *c.min - v);
  if (c.max) e = std::max(e, v - *c.max);
  return e;
}

std::string last_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last.empty() ? "no output" : last;
}

// Reads a finished run's metrics.json into `run`; false (with run.error) when it cannot.
bool read_run(const fs::path& dir, std::size_t check_count, SuiteRun& run) {
  const fs::path file = dir / "metrics.json";
  try {
    MetricsFile m = read_metrics_json(file);
    if (!m.seed) throw std::runtime_error(file.string() + ": seed: expected a whole number");
    if (!m.checks || m.checks->size() != check_count)
      throw std::runtime_error(file.string() + ": its checks differ from the scenario's");
    run.metrics = std::move(m.metrics);
    run.run_seed = *m.seed;
    for (const MetricsCheck& c : *m.checks) run.check_values.push_back(c.value);
    return true;
  } catch (const std::exception& e) {
    run.error = e.what();
    return false;
  }
}

struct Job {
  std::size_t scenario = 0, run = 0;
};

}  // namespace

SuiteCheck judge_check(const CheckSpec& spec, const std::vector<std::optional<double>>& values) {
  SuiteCheck c;
  c.spec = spec;
  c.values = values;
  std::vector<double> finite;
  bool all_present = !values.empty();
  for (const auto& v : values) {
    const bool ok = v && std::isfinite(*v);
    c.passes.push_back(ok && within(spec, *v));
    if (ok) finite.push_back(*v);
    else all_present = false;
  }
  if (finite.empty()) return c;  // no value: the check fails
  const SampleSummary s = summarize(finite);
  switch (spec.over) {
    case CheckOver::kMedian: c.value = s.median; break;
    case CheckOver::kMean: c.value = s.mean; break;
    case CheckOver::kWorst:
    case CheckOver::kEvery: {
      c.value = *std::max_element(finite.begin(), finite.end(),
                                  [&](double a, double b) { return excess(spec, a) < excess(spec, b); });
      break;
    }
  }
  // worst and every need every seed's value; median and mean take the seeds that have one.
  const bool needs_all = spec.over == CheckOver::kWorst || spec.over == CheckOver::kEvery;
  c.pass = within(spec, *c.value) && (!needs_all || all_present);
  return c;
}

bool SuiteScenario::errored() const {
  if (!error.empty()) return true;
  return std::any_of(runs.begin(), runs.end(), [](const SuiteRun& r) { return !r.finished() || !r.error.empty(); });
}

std::string SuiteScenario::status() const {
  if (errored()) return "error";
  return std::any_of(checks.begin(), checks.end(), [](const SuiteCheck& c) { return c.unexpected_failure(); }) ? "fail"
                                                                                                               : "pass";
}

bool SuiteResult::errors() const {
  return std::any_of(scenarios.begin(), scenarios.end(), [](const SuiteScenario& s) { return s.errored(); });
}

bool SuiteResult::pass() const {
  return std::all_of(scenarios.begin(), scenarios.end(), [](const SuiteScenario& s) { return s.status() == "pass"; });
}

SuiteResult run_suite(const SuiteSpec& spec, const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  SuiteResult result;
  result.seeds = spec.seeds;
  std::vector<Scenario> loaded;
  for (const auto& path : spec.scenarios) {
    loaded.push_back(load_scenario(path));  // bad scenario files stop the suite before anything runs
    require_known_metrics(loaded.back().checks);
    Scenario overridden = loaded.back();  // and so do bad overrides, named by their file and line
    for (const auto& set : spec.sets) apply_override(overridden, set);
    SuiteScenario s;
    s.name = path.filename().string();
    for (const auto& check : loaded.back().checks) s.checks.push_back({check, {}, {}, std::nullopt, false});
    if (spec.seeds.empty()) {
      s.runs.push_back({std::nullopt, 0, s.name, 0, 0, "", {}, {}});
    } else {
      for (const auto seed : spec.seeds)
        s.runs.push_back({seed, seed, fs::path(s.name) / ("seed_" + std::to_string(seed)), 0, 0, "", {}, {}});
    }
    result.scenarios.push_back(std::move(s));
  }
  {
    std::vector<std::string> names;
    for (const auto& scenario : loaded) names.push_back(scenario.name);
    require_distinct_names(spec.scenarios, names);  // run folders go by folder, reports and compares by name
  }
  std::error_code error;  // only now: bad input leaves no folder behind
  fs::create_directories(spec.out, error);
  if (error) throw ScenarioError("--out " + spec.out.string() + ": cannot create: " + error.message());

  std::vector<Job> jobs;
  for (std::size_t i = 0; i < result.scenarios.size(); ++i)
    for (std::size_t k = 0; k < result.scenarios[i].runs.size(); ++k) jobs.push_back({i, k});

  std::size_t done = 0;
  auto label = [&](const Job& j) {
    const SuiteRun& r = result.scenarios[j.scenario].runs[j.run];
    return result.scenarios[j.scenario].name + (r.seed ? " seed " + std::to_string(*r.seed) : std::string());
  };
  auto start = [&](std::size_t i) {
    const Job j = jobs[i];
    const SuiteRun& r = result.scenarios[j.scenario].runs[j.run];
    const fs::path dir = spec.out / r.dir;
    fs::create_directories(dir);
    std::vector<std::string> args = {spec.exe.string(), "run", spec.scenarios[j.scenario].string(), "--out", dir.string()};
    if (r.seed) args.insert(args.end(), {"--seed", std::to_string(*r.seed)});
    if (spec.frames) args.insert(args.end(), {"--frames", std::to_string(*spec.frames)});
    for (const auto& set : spec.sets) args.insert(args.end(), {"--set", set.key + "=" + set.value});
    if (!spec.report) args.push_back("--no-report");
    args.insert(args.end(), spec.run_flags.begin(), spec.run_flags.end());
    return spawn_process({args, dir / "run.log", dir / "run.log"});
  };
  auto finished = [&](std::size_t i, int code, double seconds, int /*running*/) {
    const Job j = jobs[i];
    SuiteScenario& s = result.scenarios[j.scenario];
    SuiteRun& r = s.runs[j.run];
    r.exit_code = code;
    r.seconds = seconds;
    const fs::path dir = spec.out / r.dir;
    if (r.finished()) read_run(dir, s.checks.size(), r);
    else r.error = last_line(dir / "run.log");
    std::ostringstream line;
    line << "[" << ++done << "/" << jobs.size() << "] " << label(j) << ": "
         << (!r.error.empty() ? "error: " + r.error : r.exit_code == 0 ? std::string("checks pass") : std::string("a check failed"))
         << " (" << format("%.1f", r.seconds) << " s)";
    say(line.str());
  };
  run_parallel(jobs.size(), spec.jobs, start, finished);

  for (SuiteScenario& s : result.scenarios) {
    std::map<std::string, std::vector<double>> samples;
    for (std::size_t k = 0; k < s.runs.size(); ++k)
      for (const auto& [key, value] : s.runs[k].metrics) {
        auto& v = s.values[key];
        v.resize(s.runs.size());
        v[k] = value;
        samples[key].push_back(value);
      }
    for (auto& [key, v] : s.values) v.resize(s.runs.size());
    for (const auto& [key, v] : samples) s.metrics[key] = summarize(v);
    for (std::size_t c = 0; c < s.checks.size(); ++c) {
      std::vector<std::optional<double>> values;
      for (const auto& r : s.runs) values.push_back(c < r.check_values.size() ? r.check_values[c] : std::nullopt);
      s.checks[c] = judge_check(s.checks[c].spec, values);
    }
  }
  return result;
}

namespace {

Json number_or_null(std::optional<double> v) { return v && std::isfinite(*v) ? Json(*v) : Json(nullptr); }

Json summary_json(const SampleSummary& s) {
  return Json{{"n", s.n},
              {"mean", number_or_null(s.mean)},
              {"std", number_or_null(s.std)},
              {"median", number_or_null(s.median)},
              {"min", number_or_null(s.min)},
              {"max", number_or_null(s.max)},
              {"ci95", Json::array({number_or_null(s.ci95_low), number_or_null(s.ci95_high)})}};
}

}  // namespace

std::string summary_json_text(const SuiteResult& result) {
  Json j;
  j["pass"] = result.pass();
  j["seeds"] = result.seeds;
  j["scenarios"] = Json::array();
  for (const SuiteScenario& s : result.scenarios) {
    Json o;
    o["name"] = s.name;
    o["status"] = s.status();
    double seconds = 0;
    for (const auto& r : s.runs) seconds += r.seconds;
    o["seconds"] = seconds;
    if (!s.error.empty()) o["error"] = s.error;
    Json runs = Json::array();
    for (const auto& r : s.runs) {
      Json run{{"seed", r.run_seed}, {"dir", r.dir.string()}, {"exit_code", r.exit_code}, {"seconds", r.seconds}};
      run["status"] = !r.error.empty() || !r.finished() ? "error" : r.exit_code == 0 ? "pass" : "fail";
      if (!r.error.empty()) run["error"] = r.error;
      Json metrics = Json::object();
      for (const auto& [key, value] : r.metrics) metrics[key] = number_or_null(value);
      run["metrics"] = metrics;
      runs.push_back(run);
    }
    o["runs"] = runs;
    Json metrics = Json::object();
    for (const auto& [key, summary] : s.metrics) {
      Json m = summary_json(summary);
      Json values = Json::array();
      for (const auto& v : s.values.at(key)) values.push_back(number_or_null(v));
      m["values"] = values;
      metrics[key] = m;
    }
    o["metrics"] = metrics;
    Json checks = Json::array();
    for (const SuiteCheck& c : s.checks) {
      Json check{{"metric", c.spec.metric}};
      if (c.spec.min) check["min"] = *c.spec.min;
      if (c.spec.max) check["max"] = *c.spec.max;
      check["over"] = to_string(c.spec.over);
      if (c.spec.expect_fail) check["expect_fail"] = *c.spec.expect_fail;
      check["value"] = number_or_null(c.value);
      Json values = Json::array();
      for (const auto& v : c.values) values.push_back(number_or_null(v));
      check["values"] = values;
      check["pass"] = c.pass;
      check["status"] = c.status();
      checks.push_back(check);
    }
    o["checks"] = checks;
    j["scenarios"].push_back(o);
  }
  return j.dump(2) + "\n";
}

}  // namespace pgt::eval
