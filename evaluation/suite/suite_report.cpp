// What a user reads of a suite: the closing table, junit.xml and report.html, where each check
// shows every seed's value against its bound so that a flaky check is visible at a glance.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "evaluation/io/html_page.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/suite/suite.h"

namespace pgt::eval {
namespace {

std::string number(std::optional<double> v) {
  if (!v || !std::isfinite(*v)) return "-";
  std::ostringstream s;
  s << std::setprecision(6) << *v;
  return s.str();
}

std::string bound_text(const CheckSpec& c) {
  std::ostringstream s;
  if (c.min) s << ">= " << *c.min;
  if (c.min && c.max) s << ", ";
  if (c.max) s << "<= " << *c.max;
  return s.str();
}

std::string seeds_passing(const SuiteCheck& c) {
  const auto n = std::count(c.passes.begin(), c.passes.end(), true);
  return std::to_string(n) + "/" + std::to_string(c.passes.size());
}

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return static_cast<char>(std::toupper(ch)); });
  return s;
}

// A strip of dots, one per seed, on an axis spanning the values and the bounds; bounds as dashed
// red lines, passing seeds green, failing red, missing ones as a grey cross at the left.
std::string strip_svg(const SuiteCheck& c) {
  constexpr double kWidth = 260, kHeight = 26, kPad = 10;
  std::vector<double> xs;
  for (const auto& v : c.values)
    if (v && std::isfinite(*v)) xs.push_back(*v);
  if (c.spec.min) xs.push_back(*c.spec.min);
  if (c.spec.max) xs.push_back(*c.spec.max);
  double lo = *std::min_element(xs.begin(), xs.end()), hi = *std::max_element(xs.begin(), xs.end());
  if (hi - lo < 1e-12) lo -= 1, hi += 1;
  const double margin = 0.05 * (hi - lo);
  lo -= margin, hi += margin;
  auto x = [&](double v) { return kPad + (v - lo) / (hi - lo) * (kWidth - 2 * kPad); };
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth
    << "\" height=\"" << kHeight << "\"><line x1=\"" << kPad << "\" y1=\"13\" x2=\"" << kWidth - kPad
    << "\" y2=\"13\" stroke=\"#c8ccd2\"/>";
  for (const auto& b : {c.spec.min, c.spec.max})
    if (b)
      s << "<line x1=\"" << x(*b) << "\" y1=\"3\" x2=\"" << x(*b) << "\" y2=\"23\" stroke=\"#c9302c\" stroke-dasharray=\"3,2\"/>";
  for (std::size_t k = 0; k < c.values.size(); ++k) {
    const auto& v = c.values[k];
    if (!v || !std::isfinite(*v)) {
      s << "<text x=\"2\" y=\"17\" font-size=\"11\" fill=\"#888\">&#215;</text>";
      continue;
    }
    s << "<circle cx=\"" << x(*v) << "\" cy=\"13\" r=\"4\" fill=\"" << (c.passes[k] ? "#2e9d4b" : "#c9302c")
      << "\" fill-opacity=\"0.75\"><title>run " << k + 1 << ": " << number(v) << "</title></circle>";
  }
  s << "</svg>";
  return s.str();
}

}  // namespace

std::string suite_table(const SuiteResult& result) {
  std::ostringstream t;
  t << std::left << std::setw(22) << "scenario" << std::setw(50) << "check" << std::setw(8) << "over" << std::setw(12)
    << "value" << std::setw(20) << "bound" << std::setw(8) << "seeds" << "result\n";
  for (const SuiteScenario& s : result.scenarios) {
    for (const SuiteRun& r : s.runs)
      if (!r.error.empty()) t << std::setw(22) << s.name << "run " << r.dir.string() << ": ERROR " << r.error << "\n";
    if (s.checks.empty()) t << std::setw(22) << s.name << "(no checks)\n";
    for (const SuiteCheck& c : s.checks) {
      t << std::setw(22) << s.name << std::setw(50) << c.spec.metric << std::setw(8) << to_string(c.spec.over)
        << std::setw(12) << number(c.value) << std::setw(20) << bound_text(c.spec) << std::setw(8) << seeds_passing(c)
        << upper(c.status()) << "\n";
    }
  }
  return t.str();
}

std::string junit_xml_text(const SuiteResult& result) {
  int tests = 0, failures = 0, errors = 0, skipped = 0;
  std::ostringstream cases;
  for (const SuiteScenario& s : result.scenarios) {
    const std::string cls = html_escape(s.name);
    for (const SuiteRun& r : s.runs) {
      if (r.error.empty()) continue;
      ++tests, ++errors;
      cases << "    <testcase classname=\"" << cls << "\" name=\"run " << html_escape(r.dir.string()) << "\" time=\""
            << format("%.3f", r.seconds) << "\">\n      <error message=\"" << html_escape(r.error) << "\"/>\n    </testcase>\n";
    }
    for (const SuiteCheck& c : s.checks) {
      ++tests;
      cases << "    <testcase classname=\"" << cls << "\" name=\"" << html_escape(c.spec.metric) << "\">\n";
      const std::string detail = c.spec.metric + " = " + number(c.value) + " (" + to_string(c.spec.over) + " over " +
                                 std::to_string(c.values.size()) + " runs), expected " + bound_text(c.spec);
      if (c.unexpected_failure()) {
        ++failures;
        cases << "      <failure message=\"" << html_escape(detail) << "\"/>\n";
      } else if (!c.pass) {
        ++skipped;
        cases << "      <skipped message=\"" << html_escape("expected failure: " + *c.spec.expect_fail + " (" + detail + ")")
              << "\"/>\n";
      } else if (c.spec.expect_fail) {
        cases << "      <system-out>" << html_escape("expected to fail but passed: tighten the bound (" + detail + ")")
              << "</system-out>\n";
      }
      cases << "    </testcase>\n";
    }
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"pgt suite\" tests=\"" << tests
    << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" skipped=\"" << skipped << "\">\n"
    << cases.str() << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

std::string suite_report_html(const SuiteResult& result, const std::filesystem::path& out) {
  std::ostringstream h;
  int unexpected = 0, xfail = 0, xpass = 0, total = 0;
  for (const auto& s : result.scenarios)
    for (const auto& c : s.checks) {
      ++total;
      unexpected += c.unexpected_failure();
      xfail += c.status() == "xfail";
      xpass += c.status() == "xpass";
    }
  std::string seeds = "each scenario's own seed";
  if (!result.seeds.empty()) {
    seeds = "seeds ";
    for (std::size_t k = 0; k < result.seeds.size(); ++k) seeds += (k ? ", " : "") + std::to_string(result.seeds[k]);
  }
  h << html_page_begin("pgt suite",
                       "body{margin:24px;color:#1d2330}th,td{text-align:left;vertical-align:middle}"
                       "td.num{text-align:right;font-family:ui-monospace,monospace}"
                       ".pass{background:#dff3e2;color:#176b2c;font-weight:600}.fail{background:#fbe0e0;color:#a1161b;font-weight:600}"
                       ".xfail{background:#fdf0d5;color:#8a5a00;font-weight:600}.xpass{background:#e0ecfb;color:#1a4f8a;font-weight:600}"
                       ".error{background:#fbe0e0;color:#a1161b}.why{color:#6b7280;font-size:12px}\n")
    << "<h1>pgt suite: " << (result.errors() ? "errors" : unexpected ? "failed" : "passed") << "</h1>\n<p>"
    << result.scenarios.size() << " scenarios, " << html_escape(seeds) << ". " << total << " checks: " << unexpected
    << " failed unexpectedly, " << xfail << " failed as expected, " << xpass
    << " passed although expected to fail.</p>\n"
    << "<p class=\"why\">Each dot is one seed's value (green within the bound, red outside); dashed lines are the "
       "bounds. The check holds the statistic in <i>over</i> against them.</p>\n"
    << "<table><tr><th>scenario</th><th>check</th><th>bound</th><th>over</th><th>value</th><th>seeds</th>"
       "<th>every seed</th><th>result</th></tr>\n";
  for (const SuiteScenario& s : result.scenarios) {
    for (const SuiteRun& r : s.runs)
      if (!r.error.empty())
        h << "<tr><td>" << html_escape(s.name) << "</td><td colspan=\"6\">run " << html_escape(r.dir.string()) << ": "
          << html_escape(r.error) << "</td><td class=\"error\">error</td></tr>\n";
    for (const SuiteCheck& c : s.checks) {
      h << "<tr><td>" << html_escape(s.name) << "</td><td>" << html_escape(c.spec.metric) << "</td><td class=\"num\">"
        << html_escape(bound_text(c.spec)) << "</td><td>" << to_string(c.spec.over) << "</td><td class=\"num\">"
        << number(c.value) << "</td><td class=\"num\">" << seeds_passing(c) << "</td><td>" << strip_svg(c)
        << "</td><td class=\"" << c.status() << "\">" << c.status();
      if (c.spec.expect_fail) h << "<div class=\"why\">expected to fail: " << html_escape(*c.spec.expect_fail) << "</div>";
      h << "</td></tr>\n";
    }
  }
  h << "</table>\n<h2>Runs</h2>\n<ul>\n";
  for (const SuiteScenario& s : result.scenarios)
    for (const SuiteRun& r : s.runs) {
      const auto page = r.dir / "report.html";
      h << "<li>" << html_escape(s.name) << " seed " << r.run_seed << ": ";
      if (std::filesystem::exists(out / page))
        h << "<a href=\"" << html_escape(page.generic_string()) << "\">report</a>";
      else
        h << html_escape(r.dir.generic_string());
      h << " (" << format("%.1f", r.seconds) << " s)</li>\n";
    }
  h << "</ul>\n" << html_page_end();
  return h.str();
}

namespace {

// The metrics a results page shows for a scenario: what its checks name, the grid's headline
// figures, each object's speed and orientation figures, and the tracker's and the frame's time.
bool headline(const std::string& key) {
  static const char* const kGrid[] = {"grid.dynamic_tpr", "grid.dynamic_fpr", "grid.nees_mean", "grid.occupancy_precision",
                                      "grid.occupancy_recall", "timing_ms.tracking", "timing_ms.total", "particles.mean"};
  static const char* const kObject[] = {".speed_lag_frames", ".speed_mae_kmh", ".speed_converge_frames",
                                        ".speed_mae_all_kmh", ".orientation_motion_mean_deg",
                                        ".orientation_motion_std_deg", ".orientation_motion_mae_deg"};
  for (const char* k : kGrid)
    if (key == k) return true;
  if (key.rfind("objects.", 0) != 0) return false;
  for (const char* suffix : kObject) {
    const std::string sfx = suffix;
    if (key.size() > sfx.size() && key.compare(key.size() - sfx.size(), sfx.size(), sfx) == 0) return true;
  }
  return false;
}

std::string spread(const SampleSummary& m) {
  if (m.n == 0) return "-";
  std::string text = number(m.median);
  if (m.n > 1) text += " (" + number(m.min) + "–" + number(m.max) + ")";
  return text;
}

}  // namespace

std::string suite_markdown(const SuiteResult& result, const std::string& command) {
  std::ostringstream md;
  md << "# Suite results\n\nMade by `" << command << "` (this page is its `--markdown` output; no figure is copied by hand).\n\n";
  std::string seeds = "each scenario's own seed";
  if (!result.seeds.empty()) {
    seeds = "seeds ";
    for (std::size_t k = 0; k < result.seeds.size(); ++k) seeds += (k ? ", " : "") + std::to_string(result.seeds[k]);
  }
  md << "Figures: median over " << seeds << " (min–max in brackets); stereo sensor unless a scenario says otherwise.\n\n";
  md << "## Checks\n\n| scenario | check | bound | over | value | seeds passing | result |\n|---|---|---|---|---|---|---|\n";
  for (const SuiteScenario& s : result.scenarios)
    for (const SuiteCheck& c : s.checks) {
      md << "| " << s.name << " | `" << c.spec.metric << "` | " << bound_text(c.spec) << " | " << to_string(c.spec.over)
         << " | " << number(c.value) << " | " << seeds_passing(c) << " | " << c.status();
      if (c.spec.expect_fail) md << ": " << *c.spec.expect_fail;
      md << " |\n";
    }
  md << "\n## Headline metrics\n";
  for (const SuiteScenario& s : result.scenarios) {
    md << "\n### " << s.name << "\n\n| metric | value |\n|---|---|\n";
    for (const auto& [key, summary] : s.metrics) {
      const std::string& metric = key;  // (a structured binding cannot be captured before C++20)
      const bool checked = std::any_of(s.checks.begin(), s.checks.end(), [&](const SuiteCheck& c) { return c.spec.metric == metric; });
      if (checked || headline(key)) md << "| `" << key << "` | " << spread(summary) << " |\n";
    }
  }
  return md.str();
}

}  // namespace pgt::eval
