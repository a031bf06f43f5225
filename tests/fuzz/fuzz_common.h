#pragma once
// Shared by the libFuzzer targets (tests/fuzz/README.md): a scratch folder of this process, files
// written there, and the rule every target checks: an input the bench refuses is refused with one
// line naming what is wrong (a ScenarioError or std::invalid_argument whose message holds no
// newline); anything else (a crash, a sanitizer report, another exception) is a finding.
#include <unistd.h>

#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace pgt::fuzz {

// /tmp/pgt-fuzz-<pid>/, created once; the same files are overwritten on every input.
inline const std::filesystem::path& scratch() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("pgt-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

inline void write(const std::filesystem::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The message of a refused input must be one line, not empty.
inline void check_one_line(const char* what, const std::string& message) {
  if (message.empty() || message.find('\n') != std::string::npos) {
    std::fprintf(stderr, "%s: refusal is not one line: [%s]\n", what, message.c_str());
    std::abort();
  }
}

}  // namespace pgt::fuzz
