#pragma once
// The command line shared by the subcommands that run a scenario: SCENARIO_DIR or
// --sumocfg FILE [--ego ID], --out, --frames, --seed, --params FILE, --set KEY=VALUE, --cache DIR,
// --no-cache, and a few extra flags. Bad command lines throw UsageError; main (cli/main.cpp) prints
// it with the command's usage and exits 2.
//
// CLI11 (packaged) was weighed and not taken: our flags are few, their values must go through the
// parameter table's one parser (64-bit seeds, sign checks), and CLI11's own help and error formats
// would have to be overridden to keep `pgt CMD: error: ...` on one line with exit 2.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/scenario/scenario.h"

namespace pgt::eval {

// A command line that cannot be read: main prints "pgt CMD: error: what" and the usage text.
struct UsageError : std::runtime_error {
  explicit UsageError(const std::string& what) : std::runtime_error(one_line(what)) {}
};

struct CommandLine {
  std::string scenario_dir, sumocfg, ego, out;
  bool ego_given = false;
  std::optional<int> frames;
  std::optional<std::uint64_t> seed;
  std::vector<std::string> params_files;     // --params FILE, in order
  std::vector<Setting> sets;                 // --set KEY=VALUE, in order
  std::map<std::string, std::string> extra;  // values of the extra flags given
  bool help = false;
  bool no_report = false;  // --no-report
  std::optional<std::string> cache_dir;  // --cache DIR
  bool no_cache = false;                 // --no-cache

  // The scenario the command line names (scenario.yaml, or a bare sumocfg with defaults).
  Scenario scenario() const;
  // Every override in the order it applies: each --params file's entries, then the --set ones.
  std::vector<Setting> overrides() const;
};

// extra_flags: further "--name" flags that take a value. require_out: --out is mandatory.
// scenario_required: exactly one of SCENARIO_DIR and --sumocfg; otherwise the one positional
// argument (a folder, say) is optional and --sumocfg is not taken. Throws UsageError with a
// one-line message.
CommandLine parse_command_line(const std::vector<std::string>& args, const std::set<std::string>& extra_flags,
                               bool require_out, bool scenario_required = true);

// A flag's value through the parameter table's parser. Throws UsageError naming the flag.
int parse_int(const std::string& flag, const std::string& text, int minimum);
// --frames N: an int >= 1 within the documented limit (pipeline/work_limits.h), else UsageError.
int parse_frames(const std::string& flag, const std::string& text);
std::uint64_t parse_seed(const std::string& flag, const std::string& text);
// --set KEY=VALUE.
Setting parse_set(const std::string& key_value);

// The sensor cache flags that each `pgt run` a sweep or a tuning starts gets: --no-cache when
// asked; the --cache DIR given (absolute); none when $PGT_CACHE_DIR is set (the children inherit
// it); else the command's own OUT/.pgt-cache, so that its runs share one.
std::vector<std::string> child_cache_args(const std::optional<std::string>& cache, bool no_cache,
                                          const std::filesystem::path& out);

// Whether stderr is a terminal (progress lines are rewritten in place there).
bool stderr_is_tty();

}  // namespace pgt::eval
