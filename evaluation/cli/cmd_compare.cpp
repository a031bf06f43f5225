// pgt compare: two suite or sweep outputs, metric by metric across seeds.
#include <iostream>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/compare/compare.h"
#include "evaluation/compare/compare_report.h"

namespace pgt::eval {
namespace fs = std::filesystem;

const char* const kCompareUsage =
    "usage: pgt compare BASE NEW [--out DIR] [--all]\n"
    "Compares two `pgt suite` (summary.json) or two `pgt sweep` (sweep.json) output folders metric by\n"
    "metric: per scenario (a sweep's scenario and parameter values) the difference of the means over the\n"
    "seeds, new - base, with its 95 % interval (Welch's t), and a verdict from the metric's declared\n"
    "direction: improved / regressed (significant at 5 %), unchanged, changed (one run a side, untested)\n"
    "or n/a (no direction). Writes DIR/compare.json, compare.md (checked metrics and significant\n"
    "changes; --all: every metric) and compare.html; DIR defaults to NEW/compare.\n"
    "NEW is broken, a regression each, when it lacks a scenario of BASE, when more of a scenario's runs\n"
    "failed than in BASE, or when a checked metric BASE has a number of is missing, null or not a number\n"
    "in more of NEW's finished runs; scenarios only NEW has are listed, not compared.\n"
    "Exit 0: no checked metric regressed; 1: a checked metric regressed or NEW is broken; 2: bad input\n"
    "(no scenario in common, unreadable files).\n";

namespace {

struct CompareLine {
  fs::path base, now, out;
  bool all = false, help = false;
};

CompareLine parse(const std::vector<std::string>& args) {
  CompareLine line;
  std::vector<std::string> positional;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      line.help = true;
    } else if (a == "--all") {
      line.all = true;
    } else if (a == "--out") {
      if (i + 1 >= args.size() || args[i + 1].empty()) throw UsageError("--out needs a folder");
      line.out = args[++i];
    } else if (a.rfind("--", 0) == 0) {
      throw UsageError("unknown flag '" + a + "'");
    } else {
      positional.push_back(a);
    }
  }
  if (line.help) return line;
  if (positional.size() != 2) throw UsageError("expected BASE and NEW, got " + std::to_string(positional.size()) + " folder(s)");
  line.base = positional[0];
  line.now = positional[1];
  if (line.out.empty()) line.out = line.now / "compare";
  return line;
}

}  // namespace

int compare_command(const std::vector<std::string>& args) {
  const CompareLine line = parse(args);
  if (line.help) {
    std::cout << kCompareUsage;
    return 0;
  }
  // Everything is read and compared before anything is written.
  const OutputSamples base = read_output(line.base);  // BASE's errors first
  const OutputSamples now = read_output(line.now);
  const Comparison comparison = compare_outputs(base, now);
  write_comparison(comparison, line.out, line.all);
  std::cout << "pgt compare: " << summary_line(comparison) << "\n"
            << "pgt compare: " << (line.out / "compare.md").string() << ", compare.json, compare.html\n";
  return comparison_exit_code(comparison);
}

}  // namespace pgt::eval
