#pragma once
// Subcommands of the pgt executable. Each takes the arguments after its name and returns the
// process exit code (0 ok, 1 a check failed; suite and sweep 2 when a run could not finish). Bad
// input is thrown (UsageError for the command line, std::exception otherwise) to pgt_main, the
// one place that prints errors. Adding a command: declare it and its usage here and add one line
// to the table in main.cpp.
#include <string>
#include <vector>

namespace pgt::eval {

// The dispatcher and the one catch (main.cpp): argv without the program name; returns the exit
// code, 2 with one line "pgt CMD: error: what" (plus the usage for a bad command line) on bad input.
int pgt_main(const std::vector<std::string>& args);

// pgt truth (SCENARIO_DIR | --sumocfg FILE [--ego ID]) [--frames N] [--seed S] [--set K=V]... --out DIR
int truth_command(const std::vector<std::string>& args);
extern const char* const kTruthUsage;

// pgt run (SCENARIO_DIR | --sumocfg FILE [--ego ID]) [--out DIR] [--frames N] [--seed S] [--params F] [--set K=V]...
int run_command(const std::vector<std::string>& args);
extern const char* const kRunUsage;

// pgt suite [SCENARIOS_DIR] [--out DIR] [--seeds A-B|A,B,...] [-j N] [--frames N] [--seed S] [--set K=V]...
int suite_command(const std::vector<std::string>& args);
extern const char* const kSuiteUsage;

// pgt sweep SCENARIO_DIR... --param KEY=V1,V2... [--seeds A-B] --out DIR [-j N] [--plan FILE];
// pgt sweep --plan FILE --point I | --count; pgt sweep --merge DIR
int sweep_command(const std::vector<std::string>& args);
extern const char* const kSweepUsage;

// pgt tune SCENARIO_DIR... --space FILE --out DIR [--budget N] [--seeds A-B] [-j N] [--plan FILE];
// pgt tune --plan FILE --point I | --count; pgt tune --merge DIR [--plan FILE]
int tune_command(const std::vector<std::string>& args);
extern const char* const kTuneUsage;

// pgt compare BASE NEW [--out DIR] [--all]: two suite or sweep outputs metric by metric across seeds;
// exit 1 when a checked metric regressed significantly.
int compare_command(const std::vector<std::string>& args);
extern const char* const kCompareUsage;

// pgt render (SCENARIO_DIR | --sumocfg FILE [--ego ID]) --frame N --out DIR [--set K=V]...
int render_command(const std::vector<std::string>& args);
extern const char* const kRenderUsage;

// pgt cache [size | list | trim [--max-size SIZE] | clear] [--cache DIR]: the sensor cache.
int cache_command(const std::vector<std::string>& args);
extern const char* const kCacheUsage;

// pgt params [PREFIX]: every settable key with type, default, range, unit and doc.
int params_command(const std::vector<std::string>& args);
extern const char* const kParamsUsage;

}  // namespace pgt::eval
