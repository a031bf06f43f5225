// libFuzzer target: scenario.yaml loading and the stage configurations built from it (every block:
// sumo, camera, odometry, tracker, stereo, reconstruction, parameters, checks). The file sits in a
// scenario folder beside a copy of follow_leader's .sumocfg and net, so `sumo.config:
// follow_leader.sumocfg` loads, and a generator's parameters are planned as `pgt run` would.
#include <cstdint>
#include <string>

#include "evaluation/pipeline/pipeline.h"
#include "evaluation/scenario/scenario.h"
#include "evaluation/scenario/scenario_generator.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const fs::path d = pgt::fuzz::scratch() / "scenario";
    fs::create_directories(d);
    const fs::path source = fs::path(PGT_SOURCE_DIR) / "scenarios" / "follow_leader";
    for (const char* name : {"follow_leader.sumocfg", "follow_leader.rou.xml"})
      fs::copy_file(source / name, d / name, fs::copy_options::overwrite_existing);
    return d;
  }();
  pgt::fuzz::write(dir / "scenario.yaml", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    pgt::eval::Scenario scenario = pgt::eval::load_scenario(dir);
    const pgt::eval::StageConfigs configs = pgt::eval::make_stage_configs(scenario, 1);
    (void)pgt::eval::plan_generated_world(scenario, configs.tracker.grid);
  } catch (const pgt::eval::ScenarioError& e) {
    pgt::fuzz::check_one_line("scenario.yaml", e.what());
  }
  return 0;
}
