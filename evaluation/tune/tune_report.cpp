// trials.csv, best.yaml, pareto.csv and report.html of a tuning.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>

#include "evaluation/io/html_page.h"
#include "evaluation/io/process.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/compare/metric_directions.h"
#include "evaluation/tune/tune.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

std::string number_text(double v) {
  if (!std::isfinite(v)) return "";
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

std::string shown(double v) { return std::isfinite(v) ? number_text(v) : "-"; }

// A YAML scalar that reads back as the same text: plain when it is safe, else double-quoted.
std::string yaml_scalar(const std::string& v) {
  const bool plain = !v.empty() && std::all_of(v.begin(), v.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '.' || c == '-' || c == '+';
  });
  if (plain) return v;
  std::string q = "\"";
  for (char c : v) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

const TrialResult* baseline_of(const std::vector<TrialResult>& results) {
  for (const auto& r : results)
    if (r.trial.number == 0) return &r;
  return nullptr;
}

std::string trials_csv(const Tuning& tuning, const std::vector<TrialResult>& results) {
  const TuneSpace& space = tuning.spec.space;
  std::ostringstream c;
  c << "trial,generation,index";
  for (const auto& p : space.parameters) c << "," << csv_field(p.key);
  for (const auto& t : space.objective) c << "," << csv_field(t.metric.text);
  for (const auto& k : space.constraints) c << "," << csv_field("constraint:" + k.metric.text);
  if (space.second_objective) c << "," << csv_field("second:" + space.second_objective->text);
  c << ",objective,feasible,seconds,reason\n";
  for (const auto& r : results) {
    c << r.trial.number << "," << r.trial.generation << "," << r.trial.index;
    for (std::size_t i = 0; i < space.parameters.size(); ++i)
      c << "," << (i < r.trial.params.size() ? csv_field(r.trial.params[i].second) : std::string());
    for (double v : r.terms) c << "," << number_text(v);
    for (double v : r.constraints) c << "," << number_text(v);
    if (space.second_objective) c << "," << number_text(r.second);
    c << "," << number_text(r.total) << "," << (r.feasible ? 1 : 0) << "," << number_text(r.seconds) << ","
      << csv_field(r.reason) << "\n";
  }
  return c.str();
}

std::string pareto_csv(const Tuning& tuning, const std::vector<const TrialResult*>& front) {
  std::ostringstream c;
  c << "trial,generation,index";
  for (const auto& p : tuning.spec.space.parameters) c << "," << csv_field(p.key);
  c << ",objective," << csv_field(tuning.spec.space.second_objective->text) << "\n";
  for (const TrialResult* r : front) {
    c << r->trial.number << "," << r->trial.generation << "," << r->trial.index;
    for (const auto& [k, v] : r->trial.params) c << "," << csv_field(v);
    c << "," << number_text(r->total) << "," << number_text(r->second) << "\n";
  }
  return c.str();
}

struct Plot {
  std::string name, title;
  fs::path png;
};

// Objective against trial number (feasible, infeasible with a computed objective, the running best,
// the baseline), and for two objectives the trials and the front on (objective, second).
std::vector<Plot> write_plots(const Tuning& tuning, const std::vector<TrialResult>& results,
                              const std::vector<const TrialResult*>& front) {
  const fs::path dir = tuning.spec.out;
  const fs::path work = dir / (".plots-partial-" + std::to_string(::getpid()));
  fs::remove_all(work);
  fs::create_directories(work);
  std::ostringstream feasible, infeasible, best_line, all, front_data;
  double best = std::numeric_limits<double>::infinity();
  const TrialResult* baseline = baseline_of(results);
  int n_feasible = 0, n_infeasible = 0;
  for (const auto& r : results) {
    if (r.trial.number == 0) continue;
    if (r.feasible) {
      feasible << r.trial.number << "\t" << r.total << "\n";
      ++n_feasible;
      if (r.total < best) best = r.total;
    } else if (std::isfinite(r.total)) {
      infeasible << r.trial.number << "\t" << r.total << "\n";
      ++n_infeasible;
    }
    if (std::isfinite(best)) best_line << r.trial.number << "\t" << best << "\n";
    if (r.feasible && std::isfinite(r.second)) all << r.total << "\t" << r.second << "\n";
  }
  for (const TrialResult* r : front) front_data << r->total << "\t" << r->second << "\n";
  std::vector<Plot> plots;
  std::ostringstream script;
  script << "set terminal " << gnuplot_terminal(820, 420) << "\nset grid\nset key outside right top\n";
  if (n_feasible + n_infeasible > 0) {
    write_text_file(work / "feasible.dat", feasible.str());
    write_text_file(work / "infeasible.dat", infeasible.str());
    write_text_file(work / "best.dat", best_line.str());
    Plot p{"objective", "objective against trial", dir / "objective.png"};
    script << "set output 'objective.png'\nset title " << gp_quote("objective (minimised) against trial") << "\n"
           << "set xlabel 'trial'\nset ylabel 'objective'\n";
    if (baseline && baseline->feasible) script << "base = " << std::setprecision(10) << baseline->total << "\n";
    script << "plot ";
    std::vector<std::string> parts;
    if (n_feasible) parts.push_back("'feasible.dat' using 1:2 with points pt 7 lc rgb '#1f77b4' title 'feasible'");
    if (n_infeasible) parts.push_back("'infeasible.dat' using 1:2 with points pt 2 ps 1.5 lc rgb '#d62728' title 'infeasible'");
    if (n_feasible) parts.push_back("'best.dat' using 1:2 with steps lw 2 lc rgb '#2ca02c' title 'best so far'");
    if (baseline && baseline->feasible) parts.push_back("base with lines dt 2 lc rgb '#555555' title 'defaults (trial 0)'");
    for (std::size_t i = 0; i < parts.size(); ++i) script << (i ? ", \\\n     " : "") << parts[i];
    script << "\nunset output\n";
    plots.push_back(p);
  }
  if (tuning.spec.space.second_objective && !front.empty()) {
    write_text_file(work / "all.dat", all.str());
    write_text_file(work / "front.dat", front_data.str());
    Plot p{"pareto", "Pareto front", dir / "pareto.png"};
    script << "set output 'pareto.png'\nset title " << gp_quote("feasible trials and their Pareto front") << "\n"
           << "set xlabel 'objective'\nset ylabel " << gp_quote(tuning.spec.space.second_objective->text) << "\n"
           << "plot 'all.dat' using 1:2 with points pt 7 lc rgb '#aaaaaa' title 'feasible trials', "
           << "'front.dat' using 1:2 with linespoints pt 7 lw 2 lc rgb '#d62728' title 'Pareto front'\nunset output\n";
    plots.push_back(p);
  }
  if (!plots.empty()) {
    write_text_file(work / "tune.gp", script.str());
    try {
      run_tool({"gnuplot", "tune.gp"}, work / "gnuplot.log", dir.string(), work);
      for (const auto& p : plots) {
        if (!fs::exists(work / p.png.filename())) throw std::runtime_error(p.png.string() + ": gnuplot wrote no image");
        fs::rename(work / p.png.filename(), p.png);
      }
    } catch (...) {
      fs::remove_all(work);
      throw;
    }
  }
  fs::remove_all(work);
  return plots;
}

std::string report_html(const Tuning& tuning, const TuneState& state, const std::vector<Plot>& plots,
                        const TrialResult* best, const TrialResult* baseline) {
  const TuneSpace& space = tuning.spec.space;
  std::ostringstream h;
  h << html_page_begin("pgt tune " + tuning.id, std::string(kNumberTablesCss) + ".bad{color:#b00}.good{color:#070}\n");
  int feasible = 0;
  for (const auto& r : state.finished) feasible += r.feasible && r.trial.number > 0 ? 1 : 0;
  const int search_trials = static_cast<int>(state.finished.size()) - (baseline ? 1 : 0);
  h << "<h1>Tuning " << tuning.id << "</h1>\n<p>" << search_trials << " search trials finished (" << feasible
    << " feasible) of a budget of " << tuning.generations() * tuning.search.population << " ("
    << tuning.generations() << " generations of " << tuning.search.population << "), "
    << (tuning.search.objectives == 1 ? "CMA-ES" : "NSGA-II") << " (pagmo), seed " << tuning.search.seed << ". ";
  if (!state.complete())
    h << "<span class=\"bad\">Not finished: " << state.pending.size() << " trials of generation " << state.generation
      << " to run.</span>";
  else if (state.stopped)
    h << "The search stopped on its own after " << state.generations_done << " generations (flat objective).";
  h << "</p>\n<table><tr><th class=\"l\">scenarios</th><td class=\"l\">";
  for (std::size_t i = 0; i < tuning.scenario_names.size(); ++i) h << (i ? ", " : "") << html_escape(tuning.scenario_names[i]);
  h << "</td></tr>\n<tr><th class=\"l\">seeds</th><td class=\"l\">";
  if (tuning.spec.seeds.empty()) h << "each scenario's sumo.seed";
  for (std::size_t i = 0; i < tuning.spec.seeds.size(); ++i) h << (i ? ", " : "") << tuning.spec.seeds[i];
  h << "</td></tr>\n<tr><th class=\"l\">frames</th><td class=\"l\">"
    << (tuning.spec.frames ? std::to_string(*tuning.spec.frames) : std::string("each scenario's")) << "</td></tr>\n";
  for (const auto& set : tuning.spec.sets)
    h << "<tr><th class=\"l\">--set</th><td class=\"l\">" << html_escape(set.key + "=" + set.value) << "</td></tr>\n";
  h << "<tr><th class=\"l\">objective</th><td class=\"l\">";
  for (std::size_t i = 0; i < space.objective.size(); ++i)
    h << (i ? " + " : "") << number_text(space.objective[i].weight) << " &times; " << html_escape(space.objective[i].metric.text);
  h << "</td></tr>\n";
  for (const auto& c : space.constraints)
    h << "<tr><th class=\"l\">constraint</th><td class=\"l\">" << (c.min ? number_text(*c.min) + " &le; " : "")
      << html_escape(c.metric.text) << (c.max ? " &le; " + number_text(*c.max) : "") << "</td></tr>\n";
  if (space.second_objective)
    h << "<tr><th class=\"l\">second objective</th><td class=\"l\">" << html_escape(space.second_objective->text) << "</td></tr>\n";
  h << "</table>\n<p>Every trial is in <a href=\"trials.csv\">trials.csv</a>"
    << (space.second_objective ? ", the front in <a href=\"pareto.csv\">pareto.csv</a>" : "")
    << "; the best trial's values in <a href=\"best.yaml\">best.yaml</a> (use it with <code>--params</code>); each trial's "
       "runs in trials/&lt;n&gt;/.</p>\n";

  for (const auto& p : plots)
    h << "<h2>" << html_escape(p.title) << "</h2>\n<img alt=\"" << html_escape(p.name) << "\" src=\"data:image/png;base64,"
      << base64(read_file(p.png)) << "\">\n";

  h << "<h2>Best trial against the defaults</h2>\n";
  if (!best) {
    h << "<p class=\"bad\">No feasible trial yet.</p>\n";
  } else {
    h << "<p>Trial " << best->trial.number << " (generation " << best->trial.generation << "): objective "
      << shown(best->total);
    if (baseline) h << ", defaults (trial 0): " << shown(baseline->total) << (baseline->feasible ? "" : " (infeasible: " + html_escape(baseline->reason) + ")");
    h << ".</p>\n<table><tr><th class=\"l\">parameter</th><th>best</th></tr>\n";
    for (const auto& [k, v] : best->trial.params)
      h << "<tr><td class=\"l\">" << html_escape(k) << "</td><td>" << html_escape(v) << "</td></tr>\n";
    h << "</table>\n<p>Median over the seeds of each metric; lower or higher is better as <code>pgt compare</code> "
         "judges it (none: no direction). For a test across seeds, run both through <code>pgt suite --seeds</code> and "
         "<code>pgt compare</code>.</p>\n";
    for (const auto& scenario : tuning.scenario_names) {
      const auto b = best->medians.find(scenario);
      if (b == best->medians.end()) continue;
      h << "<h3>" << html_escape(scenario) << "</h3>\n<table><tr><th class=\"l\">metric</th><th>defaults</th><th>best</th>"
        << "<th>best &minus; defaults</th><th class=\"l\">better</th></tr>\n";
      const std::map<std::string, double>* base = nullptr;
      if (baseline)
        if (const auto it = baseline->medians.find(scenario); it != baseline->medians.end()) base = &it->second;
      for (const auto& [metric, value] : b->second) {
        if (metric.rfind("objects.", 0) != 0 && metric.rfind("grid.", 0) != 0 && metric.rfind("timing_ms.", 0) != 0 &&
            metric.rfind("particles.", 0) != 0)
          continue;
        double bv = std::numeric_limits<double>::quiet_NaN();
        if (base)
          if (const auto it = base->find(metric); it != base->end()) bv = it->second;
        const auto dir = direction_of(metric);
        std::string cls;
        if (dir && std::isfinite(bv) && std::isfinite(value) && value != bv) {
          const bool lower = dir->better == Better::lower, higher = dir->better == Better::higher;
          if (lower || higher) cls = ((value < bv) == lower) ? "good" : "bad";
        }
        h << "<tr><td class=\"l\">" << html_escape(metric) << "</td><td>" << shown(bv) << "</td><td>" << shown(value)
          << "</td><td" << (cls.empty() ? "" : " class=\"" + cls + "\"") << ">"
          << (std::isfinite(bv) && std::isfinite(value) ? number_text(value - bv) : "-") << "</td><td class=\"l\">"
          << (dir ? to_string(dir->better) : std::string("-")) << "</td></tr>\n";
      }
      h << "</table>\n";
    }
  }
  h << html_page_end();
  return h.str();
}

}  // namespace

std::vector<const TrialResult*> pareto_front(const std::vector<TrialResult>& results) {
  std::vector<const TrialResult*> candidates;
  for (const auto& r : results)
    if (r.feasible && std::isfinite(r.total) && std::isfinite(r.second)) candidates.push_back(&r);
  std::vector<const TrialResult*> front;
  for (const TrialResult* a : candidates) {
    const bool dominated = std::any_of(candidates.begin(), candidates.end(), [&](const TrialResult* b) {
      return b->total <= a->total && b->second <= a->second && (b->total < a->total || b->second < a->second);
    });
    if (!dominated) front.push_back(a);
  }
  std::sort(front.begin(), front.end(), [](const TrialResult* a, const TrialResult* b) {
    return a->total != b->total ? a->total < b->total : a->trial.number < b->trial.number;
  });
  return front;
}

const TrialResult* best_trial(const std::vector<TrialResult>& results) {
  const TrialResult* best = nullptr;
  for (const auto& r : results)
    if (r.trial.number > 0 && r.feasible && (!best || r.total < best->total)) best = &r;
  return best;
}

std::string best_yaml(const Tuning& tuning, const TrialResult& best, const TrialResult* baseline) {
  std::ostringstream y;
  y << "# pgt tune " << tuning.id << ": best trial " << best.trial.number << " (generation " << best.trial.generation
    << ") of " << tuning.scenario_names.size() << " scenario(s), objective " << shown(best.total);
  if (baseline) y << "; defaults " << shown(baseline->total) << (baseline->feasible ? "" : " (infeasible)");
  y << "\n# use with: pgt run|suite|sweep|tune ... --params best.yaml\n";
  for (const auto& [k, v] : best.trial.params) y << k << ": " << yaml_scalar(v) << "\n";
  return y.str();
}

TuneOutputs write_tune_outputs(const Tuning& tuning, const TuneState& state) {
  TuneOutputs out;
  const fs::path dir = tuning.spec.out;
  std::vector<TrialResult> results = state.finished;
  std::sort(results.begin(), results.end(),
            [](const TrialResult& a, const TrialResult& b) { return a.trial.number < b.trial.number; });
  out.csv = dir / "trials.csv";
  write_text_file(out.csv, trials_csv(tuning, results));
  const TrialResult* baseline = baseline_of(results);
  const std::vector<const TrialResult*> front =
      tuning.spec.space.second_objective ? pareto_front(results) : std::vector<const TrialResult*>{};
  const TrialResult* best = best_trial(results);
  if (tuning.spec.space.second_objective) {
    // The front's lowest first objective; the baseline is not a candidate.
    best = nullptr;
    for (const TrialResult* r : front)
      if (r->trial.number > 0 && (!best || r->total < best->total)) best = r;
    out.pareto = dir / "pareto.csv";
    write_text_file(out.pareto, pareto_csv(tuning, front));
  }
  if (best) {
    out.best = dir / "best.yaml";
    out.best_trial = *best;
    write_text_file(out.best, best_yaml(tuning, *best, baseline));
  }
  const auto plots = write_plots(tuning, results, front);
  out.report = dir / "report.html";
  TuneState sorted = state;
  sorted.finished = results;
  write_text_file(out.report, report_html(tuning, sorted, plots, best, baseline));
  return out;
}

}  // namespace pgt::eval
