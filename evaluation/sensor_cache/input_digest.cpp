#include "evaluation/sensor_cache/input_digest.h"

#include <set>
#include <sstream>

#include "evaluation/sensor_cache/bench_build.h"  // generated: PGT_BENCH_BUILD
#include "evaluation/sensor_cache/sha256.h"
#include "sim/scenery.h"

namespace pgt::eval {

namespace fs = std::filesystem;

std::string bench_build() { return PGT_BENCH_BUILD; }

std::vector<fs::path> sumo_input_files(const fs::path& sumocfg) {
  std::vector<fs::path> files = {sumocfg};
  std::set<fs::path> seen = {sumocfg.lexically_normal()};
  auto add = [&](const fs::path& file) {
    if (seen.insert(file.lexically_normal()).second) files.push_back(file);
  };
  for (const fs::path& file : sim::sumocfg_files(sumocfg, {"net-file", "route-files", "additional-files", "weight-files"}))
    add(file);
  // Includes, breadth first (a file met twice is read once: no cycle runs forever). The net is
  // netconvert's output and includes nothing.
  for (std::size_t i = 1; i < files.size(); ++i) {
    const std::string name = files[i].filename().string();
    if (name.size() >= 8 && name.compare(name.size() - 8, 8, ".net.xml") == 0) continue;
    std::error_code ec;
    if (!fs::is_regular_file(files[i], ec)) continue;  // the key's reader names it
    for (const fs::path& included : sim::xml_includes(files[i])) add(included);
  }
  return files;
}

std::string scenario_input_digest(const Scenario& s) {
  std::ostringstream text;
  text << "build " << bench_build() << "\n";
  const fs::path yaml = s.dir / "scenario.yaml";
  std::error_code ec;
  if (!s.bare_sumocfg && fs::is_regular_file(yaml, ec)) text << "scenario.yaml " << sha256_file(yaml) << "\n";
  if (!s.sumocfg.empty() && s.generator.empty()) {
    const fs::path base = s.sumocfg.parent_path();
    for (const fs::path& file : sumo_input_files(s.sumocfg))
      text << file.lexically_relative(base).string() << " " << sha256_file(file) << "\n";
  }
  return sha256_hex(text.str());
}

}  // namespace pgt::eval
