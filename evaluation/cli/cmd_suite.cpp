// pgt suite: every scenario of a folder at each seed, checks judged over the seeds, summary.json,
// junit.xml and report.html (evaluation/suite/).
#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/report/report.h"
#include "evaluation/suite/suite.h"
#include "evaluation/sweep/sweep.h"

namespace pgt::eval {
namespace fs = std::filesystem;

const char* const kSuiteUsage =
    "usage: pgt suite [SCENARIOS_DIR] [--out DIR] [--seeds A-B|A,B,...] [-j N] [--frames N] [--seed S]\n"
    "                 [--params FILE]... [--set KEY=VALUE]... [--no-report] [--markdown FILE]\n"
    "                 [--cache DIR | --no-cache]\n"
    "Runs every scenario (each folder of SCENARIOS_DIR, default scenarios/, with a scenario.yaml) at each\n"
    "seed, N runs at a time, into DIR/<name>/seed_<s> (DIR/<name> without --seeds; default DIR out/suite),\n"
    "judges each check over the seeds (its `over`: median, mean, worst or every), prints one row per\n"
    "check and writes DIR/summary.json, DIR/junit.xml and DIR/report.html (and FILE: the checks and\n"
    "headline metrics as Markdown, e.g. docs/results.md). The stages before the tracker are recorded\n"
    "once per key in .pgt-cache beside DIR (or --cache DIR, or $PGT_CACHE_DIR) and replayed.\n"
    "Exit 0: every check passed or failed as expected (expect_fail); 1: a check failed unexpectedly;\n"
    "2: bad input or a run that could not finish.\n";

int suite_command(const std::vector<std::string>& args) {
  const CommandLine line = parse_command_line(args, {"--seeds", "-j", "--markdown"}, false, false);
  if (line.help) {
    std::cout << kSuiteUsage;
    return 0;
  }
  SuiteSpec spec;
  const std::string dir = line.scenario_dir.empty() ? "scenarios" : line.scenario_dir;
  spec.out = fs::absolute(line.out.empty() ? fs::path("out") / "suite" : fs::path(line.out));
  if (!fs::is_directory(dir)) throw UsageError(dir + ": not a folder of scenarios");
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_directory() && fs::exists(entry.path() / "scenario.yaml")) spec.scenarios.push_back(fs::absolute(entry.path()));
  std::sort(spec.scenarios.begin(), spec.scenarios.end());
  if (spec.scenarios.empty()) throw UsageError(dir + ": no scenario.yaml in any of its folders");
  if (line.extra.count("--seeds")) {
    if (line.seed) throw UsageError("give --seed or --seeds, not both");
    spec.seeds = parse_seeds(line.extra.at("--seeds"));
  } else if (line.seed) {
    spec.seeds = {*line.seed};
  }
  const bool per_seed_folders = line.extra.count("--seeds") > 0;
  if (line.extra.count("-j")) spec.jobs = parse_int("-j", line.extra.at("-j"), 1);
  spec.frames = line.frames;
  spec.sets = line.overrides();
  spec.report = !line.no_report;
  // Sensor replay: every run of the suite shares one cache, .pgt-cache beside DIR unless told
  // otherwise, so two suites side by side (a base and a change) share it too.
  if (line.no_cache) spec.run_flags.push_back("--no-cache");
  else if (line.cache_dir) spec.run_flags.insert(spec.run_flags.end(), {"--cache", *line.cache_dir});
  else if (!std::getenv("PGT_CACHE_DIR"))
    spec.run_flags.insert(spec.run_flags.end(), {"--cache", (spec.out.parent_path() / ".pgt-cache").string()});
  // run_suite creates DIR once every scenario and override has been checked.

  // Without --seeds the runs keep the one-seed layout, DIR/<name>.
  SuiteResult result;
  if (per_seed_folders) {
    result = run_suite(spec, [](const std::string& l) { std::cerr << "pgt suite: " << l << "\n"; });
  } else {
    const auto seeds = spec.seeds;
    spec.seeds.clear();
    if (!seeds.empty()) spec.run_flags.insert(spec.run_flags.end(), {"--seed", std::to_string(seeds.front())});
    result = run_suite(spec, [](const std::string& l) { std::cerr << "pgt suite: " << l << "\n"; });
    result.seeds = seeds;
  }

  std::cout << suite_table(result);
  write_text_file(spec.out / "summary.json", summary_json_text(result));
  write_text_file(spec.out / "junit.xml", junit_xml_text(result));
  write_text_file(spec.out / "report.html", suite_report_html(result, spec.out));
  if (line.extra.count("--markdown")) {
    std::string command = "pgt suite";
    for (const auto& a : args) command += " " + a;
    write_text_file(line.extra.at("--markdown"), suite_markdown(result, command));
  }
  std::cout << "summary: " << (spec.out / "summary.json").string() << ", " << (spec.out / "junit.xml").string()
            << ", " << (spec.out / "report.html").string() << "\n";
  return result.errors() ? 2 : result.pass() ? 0 : 1;
}

}  // namespace pgt::eval
