#pragma once
// File helpers shared by the evaluation tests: a fresh scratch folder under the build tree per
// test group and name, and reading a whole file.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pgt::eval::testing {

// PGT_BINARY_DIR/test_tmp/<group>/<name>, removed first so each test starts empty.
inline std::filesystem::path scratch_dir(const std::string& group, const std::string& name) {
  const auto dir = std::filesystem::path(PGT_BINARY_DIR) / "test_tmp" / group / name;
  std::filesystem::remove_all(dir);
  return dir;
}

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace pgt::eval::testing
