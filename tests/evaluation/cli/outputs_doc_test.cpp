// docs/outputs.md against a real `pgt run`: every metrics.json key and frames.csv and tracks.csv
// column the run writes is documented there, and every documented one is written. Keys are
// compared as patterns: an object's id becomes <id>, a stereo range band <band>, a list of objects
// `checks[].<field>`. The run (follow_leader's world, 20 frames, stereo, the object layer on) writes
// every key there is: a moving leader, stereo quality samples, tracks, a check with each field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "evaluation/cli/commands.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The keys in the first column (in backticks) of the table under `heading` in docs/outputs.md.
std::set<std::string> documented(const std::string& heading) {
  std::istringstream doc(testing::read_text(fs::path(PGT_SOURCE_DIR) / "docs" / "outputs.md"));
  const std::regex row("^\\| `([^`]+)` \\|");
  std::set<std::string> keys;
  bool inside = false;
  for (std::string line; std::getline(doc, line);) {
    if (line.rfind("#", 0) == 0) inside = line == heading;
    std::smatch m;
    if (inside && std::regex_search(line, m, row)) keys.insert(m[1]);
  }
  return keys;
}

// metrics.json's keys as patterns.
void key_patterns(const json& node, const std::string& prefix, std::set<std::string>& out) {
  for (const auto& [name, value] : node.items()) {
    std::string part = name;
    // objects.<id>.track.<field> nests as objects -> "<id>.track" -> field (metrics_json.h).
    if (prefix == "objects") part = name.size() > 6 && name.compare(name.size() - 6, 6, ".track") == 0 ? "<id>.track" : "<id>";
    if (prefix == "measurement") part = std::regex_replace(part, std::regex("_[0-9]+_[0-9]+m$"), "_<band>");
    const std::string key = prefix.empty() ? part : prefix + "." + part;
    if (value.is_object()) {
      key_patterns(value, key, out);
    } else {
      out.insert(key);
      if (value.is_array())
        for (const auto& item : value)
          if (item.is_object())
            for (const auto& [field, v] : item.items()) out.insert(key + "[]." + field);
    }
  }
}

std::string listed(const std::set<std::string>& keys) {
  std::string out;
  for (const auto& k : keys) out += "\n  " + k;
  return out;
}

void expect_same(const std::set<std::string>& written, const std::set<std::string>& doc, const std::string& what) {
  std::set<std::string> undocumented, unwritten;
  for (const auto& k : written)
    if (!doc.count(k)) undocumented.insert(k);
  for (const auto& k : doc)
    if (!written.count(k)) unwritten.insert(k);
  EXPECT_TRUE(undocumented.empty()) << what << " written but not in docs/outputs.md:" << listed(undocumented);
  EXPECT_TRUE(unwritten.empty()) << what << " in docs/outputs.md but not written:" << listed(unwritten);
}

TEST(OutputsDoc, EveryKeyAndColumnARunWritesIsDocumentedAndViceVersa) {
  // follow_leader's SUMO files with checks that carry every field a check can have.
  const fs::path scenario = testing::scratch_dir("outputs_doc", "scenario");
  const fs::path out = testing::scratch_dir("outputs_doc", "out");
  fs::create_directories(scenario);
  for (const auto& entry : fs::directory_iterator(fs::path(PGT_SOURCE_DIR) / "scenarios" / "follow_leader"))
    if (entry.path().extension() == ".xml" || entry.path().extension() == ".sumocfg")
      fs::copy_file(entry.path(), scenario / entry.path().filename());
  std::ofstream(scenario / "scenario.yaml")
      << "name: outputs_doc\n"
         "sumo: { config: follow_leader.sumocfg, ego: ego, seed: 1 }\n"
         "frames: 20\n"
         "dt: 0.05\n"
         "sensor: stereo\n"
         "checks:\n"
         "  - { metric: objects.leader.speed_mae_kmh, max: 100 }\n"
         "  - { metric: grid.dynamic_tpr, min: 2, expect_fail: \"a fraction is at most 1\" }\n";
  ASSERT_EQ(pgt_main({"run", scenario.string(), "--no-report", "--no-cache", "--out", out.string()}), 0);

  std::set<std::string> keys;
  key_patterns(json::parse(testing::read_text(out / "metrics.json")), "", keys);
  expect_same(keys, documented("### metrics.json keys"), "metrics.json keys");

  for (const std::string csv : {"frames.csv", "tracks.csv"}) {
    std::istringstream text(testing::read_text(out / csv));
    std::string header, column;
    std::getline(text, header);
    std::set<std::string> columns;
    for (std::istringstream h(header); std::getline(h, column, ',');) columns.insert(column);
    expect_same(columns, documented("### " + csv + " columns"), csv + " columns");
  }
}

}  // namespace
}  // namespace pgt::eval
