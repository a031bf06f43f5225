#pragma once
// The one way the bench reads YAML (scenario.yaml, --params files, tune space files): bounded before
// any tree is built or walked. yaml-cpp builds a tree whose aliases share nodes, so a file of a few
// hundred bytes can stand for 10^9 nodes (billion laughs), an alias inside its own anchor
// (`x: &x [*x]`) is a cycle that any walk follows until the stack ends, and deep nesting or a huge
// file cost stack and memory before anything reads a key. One event pass (no tree) over the text
// checks, in order of the text:
//   - nesting depth (a collection inside a collection) at most max_depth;
//   - no alias to a node that is still open (an alias cycle);
//   - the number of nodes with every alias expanded, at most max_nodes;
// and the file itself at most max_bytes, refused before it is read. Errors are std::invalid_argument,
// one line: "FILE:LINE: what" (or "FILE: what" for the file's size).
#include <cstddef>
#include <filesystem>
#include <string>

#include <yaml-cpp/yaml.h>

namespace pgt::eval {

struct YamlLimits {
  std::size_t max_bytes = std::size_t{4} << 20;  // 4 MiB: the bench's YAML files are a few KiB
  int max_depth = 64;                            // scenario.yaml nests 4 levels
  std::size_t max_nodes = 100000;                // with every alias expanded
};

// The first document of `text` (what YAML::Load reads), after the checks above; `file` names it
// in messages. yaml-cpp's own parse errors come back as "FILE:LINE: message" too.
YAML::Node parse_yaml_bounded(const std::string& text, const std::filesystem::path& file, const YamlLimits& limits = {});

// The bytes of `file`, refused (std::invalid_argument naming the file) when larger than max_bytes,
// checked before reading and while reading (a file that grows, a device).
std::string read_bounded_file(const std::filesystem::path& file, std::size_t max_bytes = YamlLimits{}.max_bytes);

// read_bounded_file, then parse_yaml_bounded.
YAML::Node load_yaml_bounded(const std::filesystem::path& file, const YamlLimits& limits = {});

}  // namespace pgt::eval
