// pgt params: the documented list of every key --set, --params files and scenario.yaml take, read
// from the parameter tables the stages declare.
#include <algorithm>
#include <iostream>
#include <stdexcept>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/scenario/scenario.h"

namespace pgt::eval {

const char* const kParamsUsage =
    "usage: pgt params [PREFIX]\n"
    "Lists every key that `--set KEY=VALUE`, `--params FILE` and the blocks of scenario.yaml take\n"
    "(only those starting with PREFIX, e.g. tracker.), with its type, default, range, unit and doc.\n"
    "Precedence: the scenario file's keys apply in file order, then each --params FILE in its order,\n"
    "then --set in command-line order; a later value of a key wins. --seed (default sumo.seed) seeds\n"
    "SUMO, the odometry noise, the road fit and the tracker; tracker.seed set explicitly wins.\n"
    "A --params FILE is YAML `key: value` lines (dotted keys, or blocks as in scenario.yaml), e.g.\n"
    "  tracker.particles_per_cell: 25\n"
    "  stereo: { sensor: ideal }\n";

int params_command(const std::vector<std::string>& args) {
  std::string prefix;
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kParamsUsage;
      return 0;
    }
    if (!a.empty() && a[0] == '-') throw UsageError("unknown option '" + a + "'");
    if (!prefix.empty()) throw UsageError("unexpected argument '" + a + "' (one PREFIX at most)");
    prefix = a;
  }
  std::vector<params::ParameterInfo> rows;
  for (auto& info : settable_parameters())
    if (info.key.rfind(prefix, 0) == 0) rows.push_back(std::move(info));
  if (rows.empty()) throw std::invalid_argument("no key starts with '" + prefix + "' (pgt params lists them all)");

  const params::ParameterInfo header{"KEY", "TYPE", "DEFAULT", "RANGE", "UNIT", "DOC"};
  std::size_t w[5] = {0, 0, 0, 0, 0};
  auto widen = [&](const params::ParameterInfo& r) {
    const std::string* cells[5] = {&r.key, &r.type, &r.default_value, &r.range, &r.unit};
    for (int i = 0; i < 5; ++i) w[i] = std::max(w[i], cells[i]->size());
  };
  widen(header);
  for (const auto& r : rows) widen(r);
  auto print = [&](const params::ParameterInfo& r) {
    const std::string* cells[5] = {&r.key, &r.type, &r.default_value, &r.range, &r.unit};
    for (int i = 0; i < 5; ++i) {
      const std::string& cell = cells[i]->empty() ? std::string("-") : *cells[i];
      std::cout << cell << std::string(w[i] - cell.size() + 2, ' ');
    }
    std::cout << r.doc << "\n";
  };
  print(header);
  for (const auto& r : rows) print(r);
  return 0;
}

}  // namespace pgt::eval
