// pgt: the bench's driver. Dispatches to the subcommands in evaluation/commands.h.
#include <iostream>
#include <string>
#include <vector>

#include "evaluation/cli/commands.h"

namespace {

struct Command {
  const char* name;
  int (*run)(const std::vector<std::string>&);
  const char* summary;
};

// One line per subcommand.
const Command kCommands[] = {
    {"run", pgt::eval::run_command, "run one scenario end to end: metrics.json, frames.csv, plots, panels, report.html"},
    {"suite", pgt::eval::suite_command, "run every scenario of a folder: table, summary.json, junit.xml"},
    {"sweep", pgt::eval::sweep_command, "parameter sweep: scenarios x values x seeds, sweep.csv and report.html (Slurm-ready)"},
    {"compare", pgt::eval::compare_command, "compare two suite or sweep outputs across seeds: compare.json, compare.md, compare.html"},
    {"truth", pgt::eval::truth_command, "write a scenario's ground truth and odometry (truth.csv, odometry.csv)"},
    {"render", pgt::eval::render_command, "render one frame: left.png, right.png, depth.tiff, ids.png"},
};

void usage(std::ostream& out) {
  out << "usage: pgt COMMAND [ARGS...]   (pgt COMMAND --help for its arguments)\n\ncommands:\n";
  for (const auto& c : kCommands) out << "  " << c.name << "\t" << c.summary << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(std::cout);
    return 0;
  }
  for (const auto& c : kCommands) {
    if (name == c.name) return c.run(std::vector<std::string>(argv + 2, argv + argc));
  }
  std::cerr << "pgt: error: unknown command '" << name << "'\n";
  usage(std::cerr);
  return 2;
}
