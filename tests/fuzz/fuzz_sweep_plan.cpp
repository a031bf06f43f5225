// libFuzzer target: the sweep plan reader (`pgt sweep --point I --plan FILE`, `--merge`), which
// re-plans the stored spec and refuses an edited or truncated plan. "@SCENARIOS@" in an input
// stands for the source tree's scenarios/ folder, so the seed corpus (plans written by `pgt sweep
// --plan`) stays valid on any checkout.
#include <cstdint>
#include <string>

#include "evaluation/scenario/scenario.h"
#include "evaluation/sweep/sweep.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  std::string text(reinterpret_cast<const char*>(data), size);
  const std::string token = "@SCENARIOS@", scenarios = std::string(PGT_SOURCE_DIR) + "/scenarios";
  for (auto pos = text.find(token); pos != std::string::npos; pos = text.find(token, pos + scenarios.size()))
    text.replace(pos, token.size(), scenarios);
  const fs::path file = pgt::fuzz::scratch() / "sweep.json";
  pgt::fuzz::write(file, text);
  try {
    const pgt::eval::SweepPlan plan = pgt::eval::read_plan(file, pgt::fuzz::scratch() / "sweep_out");
    for (const auto& point : plan.points) (void)pgt::eval::point_dir(plan, point.index);
  } catch (const pgt::eval::ScenarioError& e) {
    pgt::fuzz::check_one_line("sweep plan", e.what());
  }
  return 0;
}
