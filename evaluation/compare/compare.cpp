#include "evaluation/compare/compare.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evaluation/io/json_file.h"
#include "evaluation/io/json_numbers.h"
#include "evaluation/report/metrics_reader.h"
#include "evaluation/stats/welch.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A file of the output as JSON; its errors as CompareInputError naming the file.
json read_json(const fs::path& file) {
  try {
    return read_json_file<json>(file);
  } catch (const json::exception& e) {
    throw CompareInputError(file.string() + ": not valid JSON (" + e.what() + ")");
  } catch (const std::runtime_error& e) {
    throw CompareInputError(e.what());
  }
}

// A run's identity, not one of its metrics.
bool is_metric_key(const std::string& key) { return key != "seed" && key != "scenario"; }

// A finite number, or nullopt for null, NaN or anything else.
std::optional<double> finite(const json& v) {
  if (!v.is_number()) return std::nullopt;
  const double x = v.get<double>();
  return std::isfinite(x) ? std::optional<double>(x) : std::nullopt;
}

void add_checks(const json& scenario_or_metrics, std::set<std::string>& checked) {
  const auto checks = scenario_or_metrics.find("checks");
  if (checks == scenario_or_metrics.end() || checks->is_null()) return;
  for (const auto& c : checks->get_ref<const json::array_t&>()) checked.insert(c.at("metric").get<std::string>());
}

// DIR/<name>/metrics.json of a one-seed suite, or a sweep point's: appended as one more run.
void add_run(const fs::path& file, ScenarioSamples& s) {
  MetricsFile m;
  try {
    m = read_metrics_json(file);
  } catch (const MetricsJsonError& e) {
    throw CompareInputError(e.what());
  }
  for (const auto& [key, value] : m.metrics) s.metrics[key].push_back(value);
  if (m.seed) s.seeds.push_back(*m.seed);
  if (m.checks)
    for (const MetricsCheck& c : *m.checks) s.checked.insert(c.metric);
}

// A run's failure in a few words: "seed 3: error: no sumo".
std::string failure_text(const json& run, const std::string& fallback) {
  std::string who = fallback;
  if (run.contains("seed"))
    if (const auto seed = whole_number<std::uint64_t>(run["seed"])) who = "seed " + std::to_string(*seed);
  std::string why = "failed";
  if (run.contains("error") && run["error"].is_string() && !run["error"].get<std::string>().empty())
    why = "error: " + run["error"].get<std::string>();
  else if (run.contains("exit_code"))
    if (const auto code = whole_number<int>(run["exit_code"])) why = "exit code " + std::to_string(*code);
  return who.empty() ? why : who + ": " + why;
}

OutputSamples read_suite(const fs::path& dir) {
  const fs::path file = dir / "summary.json";
  const json root = read_json(file);
  OutputSamples out;
  out.kind = OutputSamples::Kind::suite;
  out.dir = dir;
  std::vector<bool> one_seed;  // scenarios whose values are in DIR/<name>/metrics.json
  try {
    std::vector<std::uint64_t> seeds;
    if (root.contains("seeds")) seeds = root.at("seeds").get<std::vector<std::uint64_t>>();
    for (const json& sc : root.at("scenarios").get_ref<const json::array_t&>()) {
      ScenarioSamples s;
      s.name = s.key = sc.at("name").get<std::string>();
      add_checks(sc, s.checked);
      const bool scenario_error = sc.value("status", "") == "error";
      bool runs_in_folder = false;
      // The runs and which of them failed (an error, a crash: no exit code 0 or 1).
      if (sc.contains("runs") && sc["runs"].is_array()) {
        for (const json& run : sc["runs"].get_ref<const json::array_t&>()) {
          ++s.runs;
          const std::string status = run.is_object() ? run.value("status", "") : "";
          if (status != "pass" && status != "fail") {
            ++s.failed;
            s.failures.push_back(failure_text(run, ""));
          }
        }
      }
      if (sc.contains("metrics") && sc["metrics"].is_object()) {
        // Multi-seed: per metric "values", one per seed in `seeds` order, null where a run lacked it.
        s.seeds = seeds;
        if (s.runs == 0) s.runs = static_cast<int>(seeds.size());
        for (const auto& [key, m] : sc["metrics"].items()) {
          if (!is_metric_key(key)) continue;
          auto& values = s.metrics[key];
          for (const json& v : m.at("values").get_ref<const json::array_t&>())
            if (const auto x = finite(v)) values.push_back(*x);
        }
      } else if (sc.contains("runs") && sc["runs"].is_array()) {
        // Multi-seed without the aggregate: each run's flattened metrics.
        for (const json& run : sc["runs"].get_ref<const json::array_t&>()) {
          if (run.contains("seed"))
            if (const auto seed = whole_number<std::uint64_t>(run["seed"])) s.seeds.push_back(*seed);
          if (!run.contains("metrics") || run["metrics"].is_null()) continue;
          for (const auto& [key, v] : run["metrics"].items()) {
            if (!is_metric_key(key)) continue;
            auto& values = s.metrics[key];
            if (const auto x = finite(v)) values.push_back(*x);
          }
        }
      } else if (!scenario_error) {
        // One-seed: the run's own metrics.json (a scenario that could not run has none).
        runs_in_folder = true;
        s.runs = 1;
      }
      if (scenario_error && s.failed == 0) {  // the scenario failed as a whole (no run records it)
        s.runs = std::max(s.runs, 1);
        s.failed = s.runs;
        s.failures.push_back(failure_text(sc, ""));
      }
      one_seed.push_back(runs_in_folder);
      out.scenarios.push_back(std::move(s));
    }
  } catch (const json::exception& e) {
    throw CompareInputError(file.string() + ": not a pgt suite summary (" + e.what() + ")");
  }
  // Read after the summary itself parsed whole, so its errors come first.
  for (std::size_t i = 0; i < out.scenarios.size(); ++i)
    if (one_seed[i]) add_run(dir / out.scenarios[i].name / "metrics.json", out.scenarios[i]);
  return out;
}

OutputSamples read_sweep(const fs::path& dir) {
  const fs::path file = dir / "sweep.json";
  const json plan = read_json(file);
  OutputSamples out;
  out.kind = OutputSamples::Kind::sweep;
  out.dir = dir;
  std::map<std::string, ScenarioSamples> by_key;
  try {
    const std::string id = plan.at("id").get<std::string>();
    // Two scenario folders with one name would pool into one row: refused (pgt sweep refuses them
    // now; an older sweep may hold them). Points run scenario by scenario, each as many.
    if (plan.contains("scenarios") && plan["scenarios"].is_array() && !plan["scenarios"].empty()) {
      const auto& folders = plan["scenarios"].get_ref<const json::array_t&>();
      const auto& points = plan.at("points").get_ref<const json::array_t&>();
      if (points.size() % folders.size() == 0 && !points.empty()) {
        const std::size_t per = points.size() / folders.size();
        std::map<std::string, std::string> folder_of;
        for (std::size_t k = 0; k < folders.size(); ++k) {
          const std::string name = points[k * per].at("scenario").get<std::string>();
          const std::string folder = folders[k].is_string() ? folders[k].get<std::string>() : std::string("?");
          const auto [it, fresh] = folder_of.emplace(name, folder);
          if (!fresh)
            throw CompareInputError(file.string() + ": scenarios " + it->second + " and " + folder + " have one name '" +
                                    name + "': their points cannot be told apart");
        }
      }
    }
    for (const json& p : plan.at("points").get_ref<const json::array_t&>()) {
      ScenarioSamples s;
      s.name = p.at("scenario").get<std::string>();
      s.params = p.at("params").get<std::vector<std::pair<std::string, std::string>>>();
      s.key = s.name;
      if (!s.params.empty()) {
        s.key += " [";
        for (std::size_t i = 0; i < s.params.size(); ++i)
          s.key += (i ? ", " : "") + s.params[i].first + "=" + s.params[i].second;
        s.key += "]";
      }
      auto& target = by_key.try_emplace(s.key, s).first->second;
      // A point counts once its point.json names this sweep and a finished run (exit 0 or 1); any
      // other is a failed run of its scenario.
      const int index = require_whole_number<int>(p.at("index"), "index");
      const fs::path point = dir / "points" / std::to_string(index);
      ++target.runs;
      auto failed = [&](const std::string& why) {
        ++target.failed;
        target.failures.push_back("point " + std::to_string(index) + ": " + why);
      };
      if (!fs::exists(point / "point.json")) {
        failed("not finished (no point.json)");
        continue;
      }
      const json done = read_json(point / "point.json");
      if (!done.is_object() || done.value("sweep", "") != id) {
        failed("not finished (point.json of another sweep)");
        continue;
      }
      const int code = done.contains("exit_code") ? whole_number<int>(done.at("exit_code")).value_or(-1) : -1;
      if (code != 0 && code != 1) {
        failed("exit code " + std::to_string(code));
        continue;
      }
      add_run(point / "metrics.json", target);
    }
  } catch (const json::exception& e) {
    throw CompareInputError(file.string() + ": not a pgt sweep plan (" + e.what() + ")");
  }
  for (auto& [key, s] : by_key) out.scenarios.push_back(std::move(s));
  return out;
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out;
}

// |x - target| of each value: a target metric's distance from its target.
std::vector<double> distances(const std::vector<double>& values, double target) {
  std::vector<double> d;
  for (double v : values) d.push_back(std::abs(v - target));
  return d;
}

}  // namespace

OutputSamples read_output(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw CompareInputError(dir.string() + ": no such folder");
  OutputSamples out;
  if (fs::exists(dir / "summary.json")) out = read_suite(dir);
  else if (fs::exists(dir / "sweep.json")) out = read_sweep(dir);
  else throw CompareInputError((dir / "summary.json").string() + ": missing (and no sweep.json: not a suite or sweep output)");
  std::sort(out.scenarios.begin(), out.scenarios.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  for (std::size_t i = 1; i < out.scenarios.size(); ++i)
    if (out.scenarios[i].key == out.scenarios[i - 1].key)
      throw CompareInputError(dir.string() + ": scenario '" + out.scenarios[i].key + "' appears twice");
  return out;
}

std::string to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::improved: return "improved";
    case Verdict::regressed: return "regressed";
    case Verdict::unchanged: return "unchanged";
    case Verdict::changed: return "changed";
    case Verdict::not_applicable: return "n/a";
  }
  return "n/a";
}

// Seeds a side from which the verdict is the rank test's (compare_metric).
constexpr int kRankTestMinSeeds = 4;

MetricComparison compare_metric(const std::vector<double>& base, const std::vector<double>& now,
                                const std::optional<MetricDirection>& direction, double alpha) {
  MetricComparison r;
  r.direction = direction;
  const SampleStats b = sample_stats(base), n = sample_stats(now);
  r.n_base = b.n;
  r.n_new = n.n;
  r.base_mean = b.mean;
  r.new_mean = n.mean;
  if (b.n >= 2) r.base_std = std::sqrt(b.variance);
  if (n.n >= 2) r.new_std = std::sqrt(n.variance);
  r.difference = n.mean - b.mean;

  const auto raw = welch_test(base, now, alpha);
  if (raw) {
    r.ci_low = raw->ci_low;
    r.ci_high = raw->ci_high;
    r.t = raw->t;
    r.df = raw->df;
    r.p = raw->p;
    r.significant = raw->significant;
  }
  const Better better = direction ? direction->better : Better::none;
  if (better == Better::target) {
    const auto d = welch_test(distances(base, direction->target), distances(now, direction->target), alpha);
    if (d) {
      r.p_target = d->p;
      r.significant = d->significant;
    }
  }
  // With at least 4 seeds a side the verdict rests on the Mann-Whitney U test of the values the
  // direction judges: lags and counts jump between modes across seeds (5 frames on two seeds, 110
  // on three), which Welch's t, built on means and variances, misses. Below 4 a side no rank test
  // can reach 5 % (3 against 3: p >= 0.1), so Welch's t decides, as it does for the interval.
  if (raw) {
    const bool on_target = better == Better::target;
    const auto rank = on_target ? mann_whitney_test(distances(base, direction->target), distances(now, direction->target), alpha)
                                : mann_whitney_test(base, now, alpha);
    r.p_rank = rank->p;
    if (b.n >= kRankTestMinSeeds && n.n >= kRankTestMinSeeds) {
      const bool constant_and_different = b.min == b.max && n.min == n.max && b.min != n.min;
      r.significant = rank->significant || constant_and_different;  // no rank test shows a certain change
    }
  }
  if (better == Better::none) {
    r.verdict = Verdict::not_applicable;
  } else if (!raw) {
    // n < 2 on a side: no test; only identical values say anything.
    const bool identical = b.min == b.max && n.min == n.max && b.min == n.min;
    r.verdict = identical ? Verdict::unchanged : Verdict::changed;
    r.significant = false;
  } else if (!r.significant) {
    r.verdict = Verdict::unchanged;
  } else {
    // Which way the change went: the raw difference, or the change in distance from the target.
    const double worse_by = better == Better::higher ? -r.difference
                            : better == Better::lower ? r.difference
                                                      : sample_stats(distances(now, direction->target)).mean -
                                                            sample_stats(distances(base, direction->target)).mean;
    r.verdict = worse_by > 0 ? Verdict::regressed : Verdict::improved;
  }
  return r;
}

namespace {

// "3 of 5".
std::string share(int part, int whole) { return std::to_string(part) + " of " + std::to_string(whole); }

// part/whole > part_base/whole_base, in integers (whole_base 0 counts as 0 of 0: none).
bool larger_share(int part, int whole, int part_base, int whole_base) {
  if (part <= 0 || whole <= 0) return false;
  if (whole_base <= 0) return true;
  return static_cast<long long>(part) * whole_base > static_cast<long long>(part_base) * whole;
}

// What is broken in NEW's scenario against BASE's: failed runs, checked metrics with no number.
void find_breakage(const ScenarioSamples& sb, const ScenarioSamples& sn, std::vector<Breakage>& broken) {
  const bool runs_failed = larger_share(sn.failed, sn.runs, sb.failed, sb.runs);
  if (runs_failed) {
    std::string what = share(sn.failed, sn.runs) + " run(s) failed in NEW";
    if (sb.failed > 0) what += " (BASE: " + share(sb.failed, sb.runs) + ")";
    if (!sn.failures.empty()) what += "; first: " + sn.failures.front();
    broken.push_back({sb.key, "", what});
  }
  std::set<std::string> checked = sb.checked;
  checked.insert(sn.checked.begin(), sn.checked.end());
  for (const auto& metric : checked) {
    const auto b = sb.metrics.find(metric);
    if (b == sb.metrics.end() || b->second.empty()) continue;  // BASE has no number of it either
    const auto n = sn.metrics.find(metric);
    const int n_new = n == sn.metrics.end() ? 0 : static_cast<int>(n->second.size());
    const int n_base = static_cast<int>(b->second.size());
    // Runs that finished and still have no number for it (null, a string, missing).
    const int finished_new = std::max(0, sn.runs - sn.failed), finished_base = std::max(0, sb.runs - sb.failed);
    const int lacking_new = std::max(0, finished_new - n_new), lacking_base = std::max(0, finished_base - n_base);
    if (n_new == 0) {
      if (runs_failed && finished_new == 0) continue;  // said above: no run of NEW finished
      broken.push_back({sb.key, metric, "checked metric has no number in NEW (missing, null or not a number)"});
    } else if (larger_share(lacking_new, finished_new, lacking_base, finished_base)) {
      broken.push_back({sb.key, metric, "checked metric missing, null or not a number in " +
                                            share(lacking_new, finished_new) + " finished run(s) of NEW" +
                                            (lacking_base > 0 ? " (BASE: " + share(lacking_base, finished_base) + ")"
                                                              : std::string())});
    }
  }
}

}  // namespace

Comparison compare_outputs(const OutputSamples& base, const OutputSamples& now, double alpha) {
  if (base.kind != now.kind)
    throw CompareInputError(std::string("BASE is a ") + (base.kind == OutputSamples::Kind::suite ? "suite" : "sweep") +
                            " output and NEW a " + (now.kind == OutputSamples::Kind::suite ? "suite" : "sweep") +
                            " output: compare like with like");
  std::vector<std::string> only_base, only_new;
  std::map<std::string, const ScenarioSamples*> new_by_key;
  for (const auto& s : now.scenarios) new_by_key[s.key] = &s;
  std::set<std::string> base_keys;
  for (const auto& s : base.scenarios) {
    base_keys.insert(s.key);
    if (!new_by_key.count(s.key)) only_base.push_back(s.key);
  }
  for (const auto& s : now.scenarios)
    if (!base_keys.count(s.key)) only_new.push_back(s.key);
  // No scenario in common (and both hold some): not two versions of one output.
  if (!base.scenarios.empty() && !now.scenarios.empty() && only_base.size() == base.scenarios.size()) {
    std::string message = "the two outputs hold different scenarios, none in common:";
    if (!only_base.empty()) message += " only in BASE (" + base.dir.string() + "): " + join(only_base) + ";";
    if (!only_new.empty()) message += " only in NEW (" + now.dir.string() + "): " + join(only_new) + ";";
    message.pop_back();
    throw CompareInputError(message);
  }

  Comparison c;
  c.base_dir = base.dir;
  c.new_dir = now.dir;
  c.kind = base.kind;
  c.alpha = alpha;
  c.only_new = only_new;
  for (const auto& key : only_base) c.broken.push_back({key, "", "scenario of BASE missing in NEW"});
  for (const auto& sb : base.scenarios) {
    const auto found = new_by_key.find(sb.key);
    if (found == new_by_key.end()) continue;
    const ScenarioSamples& sn = *found->second;
    find_breakage(sb, sn, c.broken);
    ScenarioComparison sc;
    sc.key = sb.key;
    for (const auto& [metric, values] : sb.metrics) {
      const auto other = sn.metrics.find(metric);
      if (values.empty()) continue;
      if (other == sn.metrics.end() || other->second.empty()) {
        sc.only_base.push_back(metric);
        continue;
      }
      MetricComparison row = compare_metric(values, other->second, direction_of(metric), alpha);
      row.scenario = sb.key;
      row.metric = metric;
      row.checked = sb.checked.count(metric) > 0 || sn.checked.count(metric) > 0;
      c.rows.push_back(std::move(row));
    }
    for (const auto& [metric, values] : sn.metrics) {
      const auto other = sb.metrics.find(metric);
      if (!values.empty() && (other == sb.metrics.end() || other->second.empty())) sc.only_new.push_back(metric);
    }
    c.scenarios.push_back(std::move(sc));
  }
  return c;
}

VerdictCounts count_verdicts(const Comparison& comparison) {
  VerdictCounts n;
  n.broken = static_cast<int>(comparison.broken.size());
  for (const auto& r : comparison.rows) {
    ++n.rows;
    switch (r.verdict) {
      case Verdict::improved: ++n.improved; break;
      case Verdict::regressed:
        ++n.regressed;
        n.regressed_checked += r.checked;
        break;
      case Verdict::unchanged: ++n.unchanged; break;
      case Verdict::changed: ++n.changed; break;
      case Verdict::not_applicable: ++n.not_applicable; break;
    }
  }
  return n;
}

int comparison_exit_code(const Comparison& comparison) {
  const VerdictCounts n = count_verdicts(comparison);
  return n.regressed_checked > 0 || n.broken > 0 ? 1 : 0;
}

}  // namespace pgt::eval
