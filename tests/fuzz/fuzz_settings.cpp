// libFuzzer target: `--set KEY=VALUE` and `--params FILE` on a real scenario (follow_leader), applied
// as `pgt run` applies them and then built into the stage configurations. The first byte chooses:
// even, the rest is a --params YAML file; odd, each line of the rest is one --set argument.
#include <cstdint>
#include <sstream>
#include <string>

#include "evaluation/cli/arguments.h"
#include "evaluation/pipeline/pipeline.h"
#include "evaluation/scenario/scenario.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  if (size == 0) return 0;
  static const pgt::eval::Scenario base = pgt::eval::load_scenario(fs::path(PGT_SOURCE_DIR) / "scenarios" / "follow_leader");
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  pgt::eval::Scenario scenario = base;
  try {
    std::vector<pgt::eval::Setting> settings;
    if (data[0] % 2 == 0) {
      const fs::path file = pgt::fuzz::scratch() / "params.yaml";
      pgt::fuzz::write(file, text);
      settings = pgt::eval::read_params_file(file);
    } else {
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);) settings.push_back(pgt::eval::parse_set(line));
    }
    for (const auto& s : settings) pgt::eval::apply_override(scenario, s);
    (void)pgt::eval::make_stage_configs(scenario, 1);
  } catch (const pgt::eval::ScenarioError& e) {
    pgt::fuzz::check_one_line("--set/--params", e.what());
  } catch (const pgt::eval::UsageError& e) {  // --set without '='
    pgt::fuzz::check_one_line("--set", e.what());
  }
  return 0;
}
