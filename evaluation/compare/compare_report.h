#pragma once
// What `pgt compare` writes: compare.json (every row, machine readable), compare.md (short, for a
// pull-request comment) and compare.html (the full table, self-contained).
#include <filesystem>
#include <string>

#include "evaluation/compare/compare.h"

namespace pgt::eval {

// "2 regressed (1 checked), 1 broken in NEW, 3 improved, 140 unchanged, 4 changed (n=1), 30 n/a";
// parts with 0 left out (except regressed and unchanged, always there).
std::string summary_line(const Comparison& comparison);

// Everything: both folders, alpha, the summary counts, the exit code, what is broken in NEW
// ("broken": scenario, metric or null, what), the scenarios only NEW has ("only_new"), the
// scenarios (with the metrics only one side has) and one object per row. Absent and non-finite numbers are null.
std::string compare_json_text(const Comparison& comparison);

// The summary line; what is broken in NEW ("Broken in NEW (each a regression):", one item per
// Breakage) and the scenarios only NEW has; then a table (scenario, metric, base mean, new mean,
// diff [95% CI], verdict) of the checked metrics and of those improved or regressed (all rows when
// all_rows), regressed first.
// At most max_rows rows; the rest are counted in a last line pointing at compare.html.
std::string compare_markdown(const Comparison& comparison, bool all_rows = false, int max_rows = 100);

// A self-contained page: the summary and every row, verdicts coloured, user text HTML-escaped.
std::string compare_html(const Comparison& comparison);

// Writes the three files into `dir` (created), each through a .tmp file and a rename. Throws
// std::runtime_error naming the file that cannot be written.
void write_comparison(const Comparison& comparison, const std::filesystem::path& dir, bool all_rows = false);

}  // namespace pgt::eval
