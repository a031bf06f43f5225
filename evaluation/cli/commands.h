#pragma once
// Subcommands of the pgt executable. Each takes the arguments after its name and returns
// the process exit code (0 ok, 1 a check failed, 2 bad input or a fault). Adding one: declare
// it here and add one line to the table in main.cpp.
#include <string>
#include <vector>

namespace pgt::eval {

// pgt truth (SCENARIO_DIR | --sumocfg FILE [--ego ID]) [--frames N] [--seed S] [--set K=V]... --out DIR
int truth_command(const std::vector<std::string>& args);

// pgt run (SCENARIO_DIR | --sumocfg FILE [--ego ID]) [--out DIR] [--frames N] [--seed S] [--set K=V]...
int run_command(const std::vector<std::string>& args);

// pgt suite [SCENARIOS_DIR] [--out DIR] [--seeds A-B|A,B,...] [-j N] [--frames N] [--seed S] [--set K=V]...
int suite_command(const std::vector<std::string>& args);

// pgt sweep SCENARIO_DIR... --param KEY=V1,V2... [--seeds A-B] --out DIR [-j N] [--plan FILE];
// pgt sweep --plan FILE --point I | --count; pgt sweep --merge DIR
int sweep_command(const std::vector<std::string>& args);

// pgt compare BASE NEW [--out DIR] [--all]: two suite or sweep outputs metric by metric across seeds;
// exit 1 when a checked metric regressed significantly.
int compare_command(const std::vector<std::string>& args);

// pgt render (SCENARIO_DIR | --sumocfg FILE [--ego ID]) --frame N --out DIR [--set K=V]...
int render_command(const std::vector<std::string>& args);

}  // namespace pgt::eval
