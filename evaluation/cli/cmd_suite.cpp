// pgt suite: every scenario of a folder, a table of checks, summary.json and JUnit XML.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/report/metrics_json.h"
#include "evaluation/report/report.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/run/run.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: pgt suite [SCENARIOS_DIR] [--out DIR] [--frames N] [--seed S] [--set KEY=VALUE]... [--no-report]\n"
    "Runs every scenario (each folder of SCENARIOS_DIR, default scenarios/, with a scenario.yaml) into\n"
    "DIR/<name> (default out/suite), prints one row per scenario and check, writes DIR/summary.json and\n"
    "DIR/junit.xml. Exit 0: all checks passed; 1: a check failed; 2: a scenario could not run.\n";

struct ScenarioOutcome {
  std::string name;
  std::optional<RunRecord> record;
  std::string error;
  double seconds = 0;
};

std::string number(std::optional<double> v) {
  if (!v || !std::isfinite(*v)) return "null";
  std::ostringstream s;
  s << std::setprecision(6) << *v;
  return s.str();
}
std::string bound_text(const CheckResult& c) {
  std::ostringstream s;
  if (c.min) s << ">= " << *c.min;
  if (c.min && c.max) s << ", ";
  if (c.max) s << "<= " << *c.max;
  return s.str();
}

std::string summary_json(const std::vector<ScenarioOutcome>& outcomes, bool pass) {
  std::ostringstream j;
  j << "{\n  \"pass\": " << (pass ? "true" : "false") << ",\n  \"scenarios\": [\n";
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const auto& o = outcomes[i];
    const std::string status = !o.record ? "error" : all_checks_pass(*o.record) ? "pass" : "fail";
    j << "    {\"name\": " << json_quote(o.name) << ", \"status\": \"" << status << "\", \"seconds\": "
      << number(o.seconds);
    if (!o.record) j << ", \"error\": " << json_quote(o.error);
    if (o.record) {
      const auto total = o.record->metrics.find("timing_ms.total");
      j << ", \"frames\": " << o.record->frames << ", \"timing_ms_total\": "
        << number(total == o.record->metrics.end() ? std::nullopt : std::optional<double>(total->second))
        << ", \"checks\": [";
      for (std::size_t k = 0; k < o.record->checks.size(); ++k) {
        const auto& c = o.record->checks[k];
        j << (k ? ", " : "") << "{\"metric\": " << json_quote(c.metric) << ", \"value\": " << number(c.value);
        if (c.min) j << ", \"min\": " << number(c.min);
        if (c.max) j << ", \"max\": " << number(c.max);
        j << ", \"pass\": " << (c.pass ? "true" : "false") << "}";
      }
      j << "]";
    }
    j << "}" << (i + 1 < outcomes.size() ? "," : "") << "\n";
  }
  j << "  ]\n}\n";
  return j.str();
}

std::string junit_xml(const std::vector<ScenarioOutcome>& outcomes) {
  int tests = 0, failures = 0, errors = 0;
  std::ostringstream cases;
  for (const auto& o : outcomes) {
    if (!o.record) {
      ++tests;
      ++errors;
      cases << "    <testcase classname=\"" << html_escape(o.name) << "\" name=\"run\" time=\"" << o.seconds
            << "\">\n      <error message=\"" << html_escape(o.error) << "\"/>\n    </testcase>\n";
      continue;
    }
    for (const auto& c : o.record->checks) {
      ++tests;
      cases << "    <testcase classname=\"" << html_escape(o.name) << "\" name=\"" << html_escape(c.metric) << "\">\n";
      if (!c.pass) {
        ++failures;
        cases << "      <failure message=\"" << html_escape(c.metric + " = " + number(c.value) + ", expected " + bound_text(c))
              << "\"/>\n";
      }
      cases << "    </testcase>\n";
    }
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"pgt suite\" tests=\"" << tests
    << "\" failures=\"" << failures << "\" errors=\"" << errors << "\">\n"
    << cases.str() << "  </testsuite>\n</testsuites>\n";
  return x.str();
}

}  // namespace

int suite_command(const std::vector<std::string>& args) {
  try {
    const CommandLine line = parse_command_line(args, {}, false, false);
    if (line.help) {
      std::cout << kUsage;
      return 0;
    }
    const std::string dir = line.scenario_dir.empty() ? "scenarios" : line.scenario_dir;
    const fs::path out = line.out.empty() ? fs::path("out") / "suite" : fs::path(line.out);
    if (!fs::is_directory(dir)) throw UsageError(dir + ": not a folder of scenarios");
    std::vector<fs::path> scenarios;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.is_directory() && fs::exists(entry.path() / "scenario.yaml")) scenarios.push_back(entry.path());
    std::sort(scenarios.begin(), scenarios.end());
    if (scenarios.empty()) throw UsageError(dir + ": no scenario.yaml in any of its folders");
    std::error_code error;
    fs::create_directories(out, error);
    if (error) throw UsageError("--out " + out.string() + ": cannot create: " + error.message());

    std::vector<ScenarioOutcome> outcomes;
    for (const auto& path : scenarios) {
      ScenarioOutcome o;
      o.name = path.filename().string();
      const auto start = std::chrono::steady_clock::now();
      try {
        RunOptions options;
        options.out = out / o.name;
        options.frames = line.frames;
        options.seed = line.seed;
        options.sets = line.sets;
        options.report = !line.no_report;
        options.progress = ::isatty(STDERR_FILENO) != 0;
        o.record = run_scenario(load_scenario(path), options);
      } catch (const std::exception& e) {
        o.error = e.what();
        std::cerr << "pgt suite: " << o.name << ": error: " << e.what() << "\n";
      }
      o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      outcomes.push_back(std::move(o));
    }

    bool pass = true, errors = false;
    std::cout << std::left << std::setw(22) << "scenario" << std::setw(52) << "check" << std::setw(12) << "value"
              << std::setw(16) << "bound" << "result\n";
    for (const auto& o : outcomes) {
      if (!o.record) {
        errors = true;
        std::cout << std::setw(22) << o.name << std::setw(52) << "run" << std::setw(12) << "-" << std::setw(16) << "-"
                  << "ERROR\n";
        continue;
      }
      if (o.record->checks.empty())
        std::cout << std::setw(22) << o.name << std::setw(52) << "(no checks)" << std::setw(12) << "-" << std::setw(16)
                  << "-" << "PASS\n";
      for (const auto& c : o.record->checks) {
        pass = pass && c.pass;
        std::cout << std::setw(22) << o.name << std::setw(52) << c.metric << std::setw(12) << number(c.value)
                  << std::setw(16) << bound_text(c) << (c.pass ? "PASS" : "FAIL") << "\n";
      }
    }
    write_text_file(out / "summary.json", summary_json(outcomes, pass && !errors));
    write_text_file(out / "junit.xml", junit_xml(outcomes));
    std::cout << "summary: " << (out / "summary.json").string() << ", " << (out / "junit.xml").string() << "\n";
    return errors ? 2 : pass ? 0 : 1;
  } catch (const UsageError& e) {
    std::cerr << "pgt suite: error: " << e.what() << "\n" << kUsage;
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "pgt suite: error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace pgt::eval
