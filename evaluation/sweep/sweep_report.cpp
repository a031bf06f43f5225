#include "evaluation/sweep/sweep_report.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iomanip>
#include <set>
#include <sstream>

#include "evaluation/io/html_page.h"
#include "evaluation/io/process.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/report/report.h"
#include "evaluation/stats/summary.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

// Grid metrics every scenario has; with the check metrics they are the sweep's accuracy metrics.
const char* const kGridMetrics[] = {"grid.velocity_rmse_mps",     "grid.dynamic_tpr",       "grid.dynamic_fpr",
                                    "grid.occupancy_precision",   "grid.occupancy_recall",  "grid.nees_mean"};
const char* const kTimings[] = {"timing_ms.sim",         "timing_ms.render",         "timing_ms.stereo",
                                "timing_ms.measurement", "timing_ms.tracking",       "timing_ms.reconstruction",
                                "timing_ms.total"};
// The x axis of the trade-off plots: the tracker's own step (the part N_C and the model change).
const char* const kTimeAxis = "timing_ms.tracking";

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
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

bool is_timing(const std::string& metric) { return metric.rfind("timing_ms.", 0) == 0; }

// The accuracy metrics of one scenario (its check metrics, then the grid's), or of all when
// scenario is empty.
std::vector<std::string> accuracy_metrics(const std::vector<SweepRow>& rows, const std::string& scenario) {
  std::set<std::string> checks;
  for (const auto& r : rows)
    if (scenario.empty() || r.point->scenario_name == scenario)
      for (const auto& [metric, pass] : r.checks)
        if (!is_timing(metric)) checks.insert(metric);
  std::vector<std::string> out(checks.begin(), checks.end());
  for (const char* g : kGridMetrics)
    if (!checks.count(g)) out.push_back(g);
  return out;
}

std::string sweep_csv(const SweepPlan& plan, const std::vector<SweepRow>& rows) {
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
    for (const auto& [metric, pass] : r.checks) passed += pass ? 1 : 0;
    c << r.point->index << "," << csv_field(r.point->scenario_name);
    for (const auto& [k, v] : r.point->params) c << "," << csv_field(v);
    c << "," << r.seed << "," << passed << "," << r.checks.size();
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

// SweepRows of one scenario grouped by the value of parameter `key`, in the parameter's order.
std::vector<std::pair<std::string, std::vector<const SweepRow*>>> group_by(const std::vector<SweepRow>& rows,
                                                                       const std::string& scenario,
                                                                       const SweepParameter& param) {
  std::vector<std::pair<std::string, std::vector<const SweepRow*>>> groups;
  for (const auto& v : param.values) {
    std::vector<const SweepRow*> members;
    for (const auto& r : rows) {
      if (r.point->scenario_name != scenario) continue;
      for (const auto& [k, value] : r.point->params)
        if (k == param.key && value == v) members.push_back(&r);
    }
    groups.emplace_back(v, std::move(members));
  }
  return groups;
}

std::vector<double> values_of(const std::vector<const SweepRow*>& rows, const std::string& key) {
  std::vector<double> out;
  for (const SweepRow* r : rows)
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
std::vector<Figure> write_tradeoff_plots(const SweepPlan& plan, const std::vector<SweepRow>& rows, const fs::path& dir,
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
                                ? std::vector<std::pair<std::string, std::vector<const SweepRow*>>>{{"", {}}}
                                : group_by(rows, scenarios[s], param);
        for (auto [value, members] : groups) {
          if (param.key.empty())
            for (const auto& r : rows)
              if (r.point->scenario_name == scenarios[s]) members.push_back(&r);
          std::vector<const SweepRow*> with_value;
          for (const SweepRow* r : members)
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
std::string sweep_markdown(const SweepPlan& plan, const std::vector<SweepRow>& rows, const std::vector<std::string>& scenarios) {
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
    auto line = [&](const std::string& name, const std::function<std::vector<double>(const std::vector<const SweepRow*>&)>& of) {
      md << "| `" << name << "` |";
      for (const auto& [value, members] : groups) md << " " << cell(of(members)) << " |";
      md << "\n";
    };
    line("checks passed (fraction)", [](const std::vector<const SweepRow*>& members) {
      std::vector<double> out;
      for (const SweepRow* r : members) out.push_back(r->pass ? 1.0 : 0.0);
      return out;
    });
    for (const auto& metric : accuracy_metrics(rows, scenario))
      line(metric, [&](const std::vector<const SweepRow*>& members) { return values_of(members, metric); });
    line(kTimeAxis, [&](const std::vector<const SweepRow*>& members) { return values_of(members, kTimeAxis); });
  }
  return md.str();
}

std::string report_html(const SweepPlan& plan, const std::vector<SweepRow>& rows, const std::vector<std::string>& scenarios,
                        const std::vector<Figure>& figures, const std::vector<int>& unfinished) {
  std::ostringstream h;
  h << html_page_begin("pgt sweep " + plan.id, std::string(kNumberTablesCss) + ".fig{display:inline-block;margin:4px}.bad{color:#b00}\n");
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
      std::vector<const SweepRow*> seed_rows, journal_rows;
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
      auto pass_fraction = [](const std::vector<const SweepRow*>& members) {
        std::vector<double> out;
        for (const SweepRow* r : members) out.push_back(r->pass ? 1.0 : 0.0);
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
  h << html_page_end();
  return h.str();
}

}  // namespace

std::optional<double> SweepRow::value(const std::string& key) const {
  const auto it = values.find(key);
  if (it == values.end() || !std::isfinite(it->second)) return std::nullopt;
  return it->second;
}

SweepReportFiles write_sweep_report(const SweepPlan& plan, const std::vector<SweepRow>& rows,
                                    const std::vector<std::string>& scenarios, const std::vector<int>& unfinished) {
  SweepReportFiles files;
  files.csv = plan.spec.out / "sweep.csv";
  write_text_file(files.csv, sweep_csv(plan, rows));
  const auto figures = write_tradeoff_plots(plan, rows, plan.spec.out, scenarios);
  if (!plan.spec.parameters.empty()) {
    files.markdown = plan.spec.out / "sweep.md";
    write_text_file(files.markdown, sweep_markdown(plan, rows, scenarios));
  }
  files.report = plan.spec.out / "report.html";
  write_text_file(files.report, report_html(plan, rows, scenarios, figures, unfinished));
  return files;
}

}  // namespace pgt::eval
