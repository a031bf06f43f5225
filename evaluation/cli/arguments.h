#pragma once
// The command line shared by the subcommands that run a scenario: SCENARIO_DIR or
// --sumocfg FILE [--ego ID], --out, --frames, --seed, --set KEY=VALUE, --cache DIR, --no-cache,
// and a few extra flags.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/pipeline/scenario.h"

namespace pgt::eval {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CommandLine {
  std::string scenario_dir, sumocfg, ego, out;
  bool ego_given = false;
  std::optional<int> frames;
  std::optional<std::uint64_t> seed;
  std::vector<std::pair<std::string, std::string>> sets;
  std::map<std::string, std::string> extra;  // values of the extra flags given
  bool help = false;
  bool no_report = false;  // --no-report
  std::optional<std::string> cache_dir;  // --cache DIR
  bool no_cache = false;                 // --no-cache

  // The scenario the command line names (scenario.yaml, or a bare sumocfg with defaults).
  Scenario scenario() const;
};

// extra_flags: further "--name" flags that take a value. require_out: --out is mandatory.
// scenario_required: exactly one of SCENARIO_DIR and --sumocfg; otherwise the one positional
// argument (a folder, say) is optional and --sumocfg is not taken. Throws UsageError with a
// one-line message.
CommandLine parse_command_line(const std::vector<std::string>& args, const std::set<std::string>& extra_flags,
                               bool require_out, bool scenario_required = true);

int parse_int(const std::string& flag, const std::string& text, int minimum);

}  // namespace pgt::eval
