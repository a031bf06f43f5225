// Bounded YAML input: size, nesting, alias cycles and alias expansion are refused before a tree is
// walked, in one line naming the file and line; ordinary files, aliases included, load as before.
#include "evaluation/io/yaml_input.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>

#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

std::string refusal(const std::string& text, const YamlLimits& limits = {}) {
  try {
    parse_yaml_bounded(text, "in.yaml", limits);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Levels of nine aliases each: 9^levels leaves.
std::string laughs(int levels) {
  std::string t = "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int k = 1; k < levels; ++k) {
    const std::string prev(1, static_cast<char>('a' + k - 1)), name(1, static_cast<char>('a' + k));
    t += name + ": &" + name + " [";
    for (int i = 0; i < 9; ++i) t += (i ? ", *" : "*") + prev;
    t += "]\n";
  }
  return t;
}

TEST(YamlInput, OrdinaryFilesAndAliasesLoad) {
  const YAML::Node n = parse_yaml_bounded("a: &x { b: 1, c: [1, 2] }\nd: *x\ne: *x\n", "in.yaml");
  EXPECT_EQ(n["d"]["c"][1].as<int>(), 2);
  EXPECT_EQ(n["e"]["b"].as<int>(), 1);
  EXPECT_TRUE(parse_yaml_bounded("", "in.yaml").IsNull());
  EXPECT_EQ(parse_yaml_bounded(laughs(4), "in.yaml")["d"].size(), 9u);  // 9^4 leaves: within bounds
}

TEST(YamlInput, AliasCyclesAreRefusedOnTheirLine) {
  EXPECT_EQ(refusal("x: &x [*x]\n"), "in.yaml:1: an alias to a node that holds it (an alias cycle)");
  EXPECT_EQ(refusal("a: 1\nt: &t\n  seed: *t\n"), "in.yaml:3: an alias to a node that holds it (an alias cycle)");
  EXPECT_EQ(refusal("a: &a [1, [2, *a]]\n"), "in.yaml:1: an alias to a node that holds it (an alias cycle)");
}

TEST(YamlInput, AliasExpansionIsBounded) {
  const auto start = std::chrono::steady_clock::now();
  const std::string why = refusal(laughs(9));  // 9^9 = 387 million leaves from 400 bytes
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  EXPECT_NE(why.find("in.yaml:"), std::string::npos) << why;
  EXPECT_NE(why.find("more than 100000 nodes with aliases expanded"), std::string::npos) << why;
  YamlLimits small;
  small.max_nodes = 10;
  EXPECT_NE(refusal("[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]\n", small).find("more than 10 nodes"), std::string::npos);
  EXPECT_EQ(refusal("[1, 2, 3, 4, 5, 6, 7, 8]\n", small), "");
}

TEST(YamlInput, NestingIsBounded) {
  EXPECT_EQ(refusal("k: " + std::string(1000, '[') + std::string(1000, ']') + "\n"), "in.yaml:1: nested deeper than 64 levels");
  std::string block;
  for (int i = 0; i < 100; ++i) block += std::string(2 * i, ' ') + "k:\n";
  EXPECT_EQ(refusal(block), "in.yaml:65: nested deeper than 64 levels");  // the 65th map opens on line 65
  EXPECT_EQ(refusal("k: " + std::string(60, '[') + std::string(60, ']') + "\n"), "");
}

TEST(YamlInput, FileSizeIsBoundedBeforeReading) {
  const fs::path dir = testing::scratch_dir("yaml_input", "size");
  fs::create_directories(dir);
  const fs::path file = dir / "big.yaml";
  std::ofstream(file) << "# " << std::string(5 << 20, 'x') << "\n";
  try {
    load_yaml_bounded(file);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": " + std::to_string(fs::file_size(file)) +
                                         " bytes: larger than the 4194304 bytes a YAML input may hold");
  }
  std::ofstream(dir / "small.yaml") << "a: 1\n";
  EXPECT_EQ(load_yaml_bounded(dir / "small.yaml")["a"].as<int>(), 1);
  EXPECT_THROW(read_bounded_file(dir / "small.yaml", 3), std::invalid_argument);
  EXPECT_THROW(load_yaml_bounded(dir / "none.yaml"), std::invalid_argument);
}

TEST(YamlInput, ParseErrorsNameFileAndLine) {
  EXPECT_EQ(refusal("a: 1\nb: [1,\n").rfind("in.yaml:", 0), 0u);
  EXPECT_EQ(refusal("a: *nowhere\n").rfind("in.yaml:1: ", 0), 0u);
}

// The fuzz corpus's limits_* inputs (tests/fuzz/corpus): each refused in one line, but the one
// within bounds. fuzz_settings' inputs carry a selector byte first.
TEST(YamlInput, FuzzCorpusLimitInputs) {
  int seen = 0;
  for (const char* target : {"fuzz_scenario_yaml", "fuzz_settings"}) {
    for (const auto& e : fs::directory_iterator(fs::path(PGT_SOURCE_DIR) / "tests" / "fuzz" / "corpus" / target)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("limits_", 0) != 0) continue;
      ++seen;
      std::string text = testing::read_text(e.path());
      if (std::string(target) == "fuzz_settings") text.erase(0, 1);
      const std::string why = refusal(text);
      SCOPED_TRACE(name + ": " + why);
      if (name.find("within_bounds") != std::string::npos) {
        EXPECT_EQ(why, "");
      } else {
        EXPECT_EQ(why.rfind("in.yaml:", 0), 0u);
        EXPECT_EQ(why.find('\n'), std::string::npos);
      }
    }
  }
  EXPECT_GE(seen, 9);
}

}  // namespace
}  // namespace pgt::eval
