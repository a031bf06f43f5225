// pgt: the bench's driver. Dispatches to the subcommands of commands.h and holds the one catch:
// a command throws on bad input (UsageError: a bad command line, printed with the command's usage;
// anything else: one line), and pgt_main prints it and returns 2.
#include <unistd.h>

#include <iostream>
#include <string>
#include <vector>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"

namespace pgt::eval {
namespace {

struct Command {
  const char* name;
  int (*run)(const std::vector<std::string>&);
  const char* const* usage;
  const char* summary;
};

// One line per subcommand.
const Command kCommands[] = {
    {"run", run_command, &kRunUsage, "run one scenario end to end: metrics.json, frames.csv, plots, panels, report.html"},
    {"suite", suite_command, &kSuiteUsage, "run every scenario of a folder: table, summary.json, junit.xml"},
    {"sweep", sweep_command, &kSweepUsage, "parameter sweep: scenarios x values x seeds, sweep.csv and report.html (Slurm-ready)"},
    {"tune", tune_command, &kTuneUsage, "parameter search (pagmo CMA-ES / NSGA-II): trials.csv, best.yaml, report.html (Slurm-ready)"},
    {"compare", compare_command, &kCompareUsage, "compare two suite or sweep outputs across seeds: compare.json, compare.md, compare.html"},
    {"cache", cache_command, &kCacheUsage, "the sensor cache: its size and recordings (list), trim to a size, clear"},
    {"params", params_command, &kParamsUsage, "list every settable key with type, default, range, unit and doc"},
    {"truth", truth_command, &kTruthUsage, "write a scenario's ground truth and odometry (truth.csv, odometry.csv)"},
    {"render", render_command, &kRenderUsage, "render one frame: left.png, right.png, depth.tiff, ids.png"},
};

void usage(std::ostream& out) {
  out << "usage: pgt COMMAND [ARGS...]   (pgt COMMAND --help for its arguments)\n\ncommands:\n";
  for (const auto& c : kCommands) out << "  " << c.name << "\t" << c.summary << "\n";
}

}  // namespace

int pgt_main(const std::vector<std::string>& args) {
  if (args.empty()) {
    usage(std::cerr);
    return 2;
  }
  const std::string& name = args[0];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(std::cout);
    return 0;
  }
  for (const auto& c : kCommands) {
    if (name != c.name) continue;
    // A progress line may be unfinished when an error arrives: clear it first on a terminal.
    const char* clear_line = ::isatty(STDERR_FILENO) ? "\r\033[K" : "";
    try {
      return c.run(std::vector<std::string>(args.begin() + 1, args.end()));
    } catch (const UsageError& e) {
      std::cerr << clear_line << "pgt " << name << ": error: " << e.what() << "\n" << *c.usage;
    } catch (const std::exception& e) {
      std::cerr << clear_line << "pgt " << name << ": error: " << one_line(e.what()) << "\n";  // any fault, one line
    }
    return 2;
  }
  std::cerr << "pgt: error: unknown command '" << one_line(name) << "'\n";
  usage(std::cerr);
  return 2;
}

}  // namespace pgt::eval
