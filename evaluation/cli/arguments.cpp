#include "evaluation/cli/arguments.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "evaluation/scenario/work_limits.h"
#include "params/parameter_table.h"

namespace pgt::eval {

int parse_int(const std::string& flag, const std::string& text, int minimum) {
  std::string why;
  const auto value = params::parse_value<int>(text, why);
  if (!value) throw UsageError(flag + ": " + why);
  if (*value < minimum) throw UsageError(flag + ": must be >= " + std::to_string(minimum) + ", got " + text);
  return *value;
}

int parse_frames(const std::string& flag, const std::string& text) {
  const int frames = parse_int(flag, text, 1);
  if (auto beyond = frames_beyond_limit(frames)) throw UsageError(flag + ": " + *beyond);
  return frames;
}

std::uint64_t parse_seed(const std::string& flag, const std::string& text) {
  std::string why;
  const auto value = params::parse_value<std::uint64_t>(text, why);
  if (!value) throw UsageError(flag + ": " + why);
  return *value;
}

Setting parse_set(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) throw UsageError("--set expects KEY=VALUE, got '" + kv + "'");
  return {kv.substr(0, eq), kv.substr(eq + 1)};
}

CommandLine parse_command_line(const std::vector<std::string>& args, const std::set<std::string>& extra_flags,
                               bool require_out, bool scenario_required) {
  CommandLine o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") o.help = true;
    else if (a == "--no-report") o.no_report = true;
    else if (a == "--no-cache") o.no_cache = true;
    else if (a == "--cache") o.cache_dir = value();
    else if (a == "--sumocfg") o.sumocfg = value();
    else if (a == "--ego") o.ego = value(), o.ego_given = true;
    else if (a == "--out") o.out = value();
    else if (a == "--frames") o.frames = parse_frames(a, value());
    else if (a == "--seed") o.seed = parse_seed(a, value());
    else if (a == "--params") o.params_files.push_back(value());
    else if (a == "--set") o.sets.push_back(parse_set(value()));
    else if (extra_flags.count(a)) o.extra[a] = value();
    else if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "'");
    else if (o.scenario_dir.empty()) o.scenario_dir = a;
    else throw UsageError("unexpected argument '" + a + "'");
  }
  if (o.help) return o;
  if (!scenario_required && !o.sumocfg.empty()) throw UsageError("--sumocfg is not taken here");
  if (scenario_required && o.scenario_dir.empty() == o.sumocfg.empty())
    throw UsageError("give either SCENARIO_DIR or --sumocfg FILE");
  if (o.ego_given && o.sumocfg.empty()) throw UsageError("--ego goes with --sumocfg (a scenario names its ego)");
  if (require_out && o.out.empty()) throw UsageError("--out DIR is required");
  if (o.no_cache && o.cache_dir) throw UsageError("--cache DIR and --no-cache exclude each other");
  return o;
}

Scenario CommandLine::scenario() const {
  return sumocfg.empty() ? load_scenario(scenario_dir) : scenario_from_sumocfg(sumocfg, ego);
}

std::vector<Setting> CommandLine::overrides() const {
  std::vector<Setting> all;
  for (const auto& file : params_files)
    for (auto& setting : read_params_file(file)) all.push_back(std::move(setting));
  all.insert(all.end(), sets.begin(), sets.end());
  return all;
}

std::vector<std::string> child_cache_args(const std::optional<std::string>& cache, bool no_cache,
                                          const std::filesystem::path& out) {
  if (no_cache) return {"--no-cache"};
  if (cache) return {"--cache", std::filesystem::absolute(*cache).string()};
  if (const char* env = std::getenv("PGT_CACHE_DIR"); env && *env) return {};
  return {"--cache", (out / ".pgt-cache").string()};
}

bool stderr_is_tty() { return ::isatty(STDERR_FILENO) != 0; }

}  // namespace pgt::eval
