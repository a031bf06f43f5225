#include "evaluation/compare/compare_report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "evaluation/io/html_page.h"
#include "evaluation/io/text_tools.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;  // keys in the order written: scenario and metric first

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json number(const std::optional<double>& v) { return v ? number(*v) : json(nullptr); }

// 4 significant digits; "-" for absent or non-finite.
std::string text(const std::optional<double>& v) {
  if (!v || std::isnan(*v)) return "-";
  if (std::isinf(*v)) return *v > 0 ? "inf" : "-inf";
  return format("%.4g", *v);
}

std::string diff_text(const MetricComparison& r) {
  std::string s = (r.difference > 0 ? "+" : "") + text(r.difference);
  if (r.ci_low && r.ci_high) s += " [" + text(r.ci_low) + ", " + text(r.ci_high) + "]";
  else s += " (n=1)";
  return s;
}

// Order of the pull-request table: what needs attention first.
int rank(Verdict v) {
  switch (v) {
    case Verdict::regressed: return 0;
    case Verdict::improved: return 1;
    case Verdict::changed: return 2;
    case Verdict::unchanged: return 3;
    case Verdict::not_applicable: return 4;
  }
  return 5;
}

// Markdown table cell: backslash-escape the characters that would end the cell or format it.
std::string md_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '\n' || c == '\r') {
      out += ' ';
      continue;
    }
    if (c == '<') {
      out += "&lt;";
      continue;
    }
    if (c == '>') {
      out += "&gt;";
      continue;
    }
    if (std::string("\\|*_`[]#~").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string verdict_cell(const MetricComparison& r) {
  std::string v = to_string(r.verdict);
  if (r.verdict == Verdict::regressed || r.verdict == Verdict::improved) v = "**" + v + "**";
  return r.checked ? v + " (checked)" : v;
}


}  // namespace

std::string summary_line(const Comparison& comparison) {
  const VerdictCounts n = count_verdicts(comparison);
  std::string s = std::to_string(n.regressed) + " regressed (" + std::to_string(n.regressed_checked) + " checked)";
  if (n.broken) s += ", " + std::to_string(n.broken) + " broken in NEW";
  if (n.improved) s += ", " + std::to_string(n.improved) + " improved";
  s += ", " + std::to_string(n.unchanged) + " unchanged";
  if (n.changed) s += ", " + std::to_string(n.changed) + " changed (n=1, untested)";
  if (n.not_applicable) s += ", " + std::to_string(n.not_applicable) + " n/a";
  return s;
}

std::string compare_json_text(const Comparison& comparison) {
  const VerdictCounts n = count_verdicts(comparison);
  json j;
  j["pgt_compare"] = 1;
  j["base"] = comparison.base_dir.string();
  j["new"] = comparison.new_dir.string();
  j["kind"] = comparison.kind == OutputSamples::Kind::suite ? "suite" : "sweep";
  j["alpha"] = comparison.alpha;
  j["summary"] = {{"line", summary_line(comparison)}, {"rows", n.rows},           {"improved", n.improved},
                  {"regressed", n.regressed},         {"regressed_checked", n.regressed_checked},
                  {"broken", n.broken},
                  {"unchanged", n.unchanged},         {"changed", n.changed},     {"n/a", n.not_applicable}};
  j["exit_code"] = comparison_exit_code(comparison);
  j["broken"] = json::array();
  for (const auto& b : comparison.broken)
    j["broken"].push_back({{"scenario", b.scenario}, {"metric", b.metric.empty() ? json(nullptr) : json(b.metric)}, {"what", b.what}});
  j["only_new"] = comparison.only_new;
  j["scenarios"] = json::array();
  for (const auto& s : comparison.scenarios)
    j["scenarios"].push_back({{"scenario", s.key}, {"only_base", s.only_base}, {"only_new", s.only_new}});
  j["rows"] = json::array();
  for (const auto& r : comparison.rows) {
    json row = {{"scenario", r.scenario},
                {"metric", r.metric},
                {"direction", r.direction ? to_string(r.direction->better) : "undeclared"},
                {"checked", r.checked},
                {"n_base", r.n_base},
                {"n_new", r.n_new},
                {"base_mean", number(r.base_mean)},
                {"new_mean", number(r.new_mean)},
                {"base_std", number(r.base_std)},
                {"new_std", number(r.new_std)},
                {"diff", number(r.difference)},
                {"ci95", r.ci_low && r.ci_high ? json::array({number(r.ci_low), number(r.ci_high)}) : json(nullptr)},
                {"t", number(r.t)},
                {"df", number(r.df)},
                {"p", number(r.p)},
                {"p_rank", number(r.p_rank)},
                {"significant", r.significant},
                {"verdict", to_string(r.verdict)}};
    if (r.direction && r.direction->better == Better::target) {
      row["target"] = r.direction->target;
      row["p_target"] = number(r.p_target);
    }
    j["rows"].push_back(std::move(row));
  }
  return j.dump(2) + "\n";
}

std::string compare_markdown(const Comparison& comparison, bool all_rows, int max_rows) {
  std::vector<const MetricComparison*> rows;
  for (const auto& r : comparison.rows)
    if (all_rows || r.checked || r.verdict == Verdict::improved || r.verdict == Verdict::regressed) rows.push_back(&r);
  std::stable_sort(rows.begin(), rows.end(), [](const auto* a, const auto* b) {
    if (rank(a->verdict) != rank(b->verdict)) return rank(a->verdict) < rank(b->verdict);
    return a->checked > b->checked;
  });
  std::string md = "**pgt compare**: " + summary_line(comparison) + "\n\n";
  if (!comparison.broken.empty()) {
    md += "Broken in NEW (each a regression):\n\n";
    for (const auto& b : comparison.broken)
      md += "- **" + md_escape(b.scenario) + "**" + (b.metric.empty() ? "" : " " + md_escape(b.metric)) + ": " +
            md_escape(b.what) + "\n";
    md += "\n";
  }
  if (!comparison.only_new.empty()) {
    md += "Only in NEW (not compared):";
    for (std::size_t i = 0; i < comparison.only_new.size(); ++i) md += (i ? ", " : " ") + md_escape(comparison.only_new[i]);
    md += "\n\n";
  }
  if (rows.empty()) return md + "No checked metrics and no significant changes.\n";
  md += all_rows ? "Every metric.\n\n" : "Checked metrics and significant changes (every metric: compare.html).\n\n";
  md += "| scenario | metric | base mean | new mean | diff [95% CI] | verdict |\n";
  md += "|---|---|---:|---:|---:|---|\n";
  const std::size_t shown = std::min(rows.size(), static_cast<std::size_t>(std::max(0, max_rows)));
  for (std::size_t i = 0; i < shown; ++i) {
    const MetricComparison& r = *rows[i];
    md += "| " + md_escape(r.scenario) + " | " + md_escape(r.metric) + " | " + text(r.base_mean) + " | " +
          text(r.new_mean) + " | " + diff_text(r) + " | " + verdict_cell(r) + " |\n";
  }
  if (shown < rows.size()) md += "\n" + std::to_string(rows.size() - shown) + " more rows in compare.html.\n";
  return md;
}

std::string compare_html(const Comparison& comparison) {
  std::string h = html_page_begin("pgt compare",
                                  "body{margin:1.5em}td.n{text-align:right;font-family:monospace}\n"
                                  "tr.regressed td{background:#f8d0d0}tr.improved td{background:#d4f0d4}\n"
                                  "tr.changed td{background:#fbeec8}tr.na td{color:#888}tr.checked td.m{font-weight:bold}\n") +
                  "<h1>pgt compare</h1>\n";
  h += "<p>BASE: <code>" + html_escape(comparison.base_dir.string()) + "</code><br>NEW: <code>" +
       html_escape(comparison.new_dir.string()) + "</code></p>\n";
  h += "<p><b>" + html_escape(summary_line(comparison)) + "</b>. Exit code " +
       std::to_string(comparison_exit_code(comparison)) +
       ".";
  if (!comparison.broken.empty()) {
    h += " Broken in NEW (each a regression):</p>\n<ul>\n";
    for (const auto& b : comparison.broken)
      h += "<li><b>" + html_escape(b.scenario) + "</b>" + (b.metric.empty() ? "" : " " + html_escape(b.metric)) + ": " +
           html_escape(b.what) + "</li>\n";
    h += "</ul>\n<p>";
  } else {
    h += " ";
  }
  if (!comparison.only_new.empty()) {
    h += "Only in NEW (not compared):";
    for (std::size_t i = 0; i < comparison.only_new.size(); ++i) h += (i ? ", " : " ") + html_escape(comparison.only_new[i]);
    h += ". ";
  }
  h += "Difference = new &minus; base with its 95&nbsp;% interval (Welch's t); verdicts at p &lt; " +
       html_escape(format("%g", comparison.alpha)) + " in the metric's declared direction; checked metrics in bold.</p>\n";
  h += "<table>\n<tr><th>scenario</th><th>metric</th><th>better</th><th>n base</th><th>n new</th><th>base mean</th>"
       "<th>base std</th><th>new mean</th><th>new std</th><th>diff [95% CI]</th><th>p (rank test)</th><th>verdict</th></tr>\n";
  for (const auto& r : comparison.rows) {
    std::string cls = r.verdict == Verdict::not_applicable ? "na" : to_string(r.verdict);
    if (r.checked) cls += " checked";
    std::string better = r.direction ? to_string(r.direction->better) : "undeclared";
    if (r.direction && r.direction->better == Better::target) better += " " + format("%g", r.direction->target);
    h += "<tr class=\"" + cls + "\"><td>" + html_escape(r.scenario) + "</td><td class=\"m\">" + html_escape(r.metric) +
         "</td><td>" + html_escape(better) + "</td><td class=\"n\">" + std::to_string(r.n_base) +
         "</td><td class=\"n\">" + std::to_string(r.n_new) + "</td><td class=\"n\">" + text(r.base_mean) +
         "</td><td class=\"n\">" + text(r.base_std) + "</td><td class=\"n\">" + text(r.new_mean) +
         "</td><td class=\"n\">" + text(r.new_std) + "</td><td class=\"n\">" + html_escape(diff_text(r)) +
         "</td><td class=\"n\">" + text(r.p_rank) + "</td><td>" +
         html_escape(to_string(r.verdict) + (r.checked ? " (checked)" : "")) + "</td></tr>\n";
  }
  h += "</table>\n";
  for (const auto& s : comparison.scenarios) {
    if (s.only_base.empty() && s.only_new.empty()) continue;
    h += "<p>" + html_escape(s.key) + ": ";
    if (!s.only_base.empty()) h += "only in BASE: " + html_escape(std::to_string(s.only_base.size())) + " metric(s) (";
    for (std::size_t i = 0; i < s.only_base.size(); ++i) h += (i ? ", " : "") + html_escape(s.only_base[i]);
    if (!s.only_base.empty()) h += ") ";
    if (!s.only_new.empty()) h += "only in NEW: " + html_escape(std::to_string(s.only_new.size())) + " metric(s) (";
    for (std::size_t i = 0; i < s.only_new.size(); ++i) h += (i ? ", " : "") + html_escape(s.only_new[i]);
    if (!s.only_new.empty()) h += ")";
    h += "</p>\n";
  }
  return h + html_page_end();
}

void write_comparison(const Comparison& comparison, const fs::path& dir, bool all_rows) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::runtime_error(dir.string() + ": cannot create: " + error.message());
  write_text_file(dir / "compare.json", compare_json_text(comparison));
  write_text_file(dir / "compare.md", compare_markdown(comparison, all_rows));
  write_text_file(dir / "compare.html", compare_html(comparison));
}

}  // namespace pgt::eval
