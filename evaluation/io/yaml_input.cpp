#include "evaluation/io/yaml_input.h"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

// The checks of yaml_input.h as yaml-cpp's parser reports the events.
class Bounds : public YAML::EventHandler {
 public:
  Bounds(const fs::path& file, const YamlLimits& limits) : file_(file), limits_(limits) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    for (const auto& open : open_)
      if (open.anchor == anchor && anchor != YAML::NullAnchor)
        fail(mark, "an alias to a node that holds it (an alias cycle)");
    const auto it = sizes_.find(anchor);
    add(mark, it == sizes_.end() ? 1 : it->second);  // yaml-cpp refuses an undefined anchor itself
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    open(mark, anchor);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Open {
    YAML::anchor_t anchor;
    std::size_t size;  // this node and its children so far, aliases expanded
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& what) const {
    throw std::invalid_argument(file_.string() + ":" + std::to_string(std::max(0, mark.line) + 1) + ": " + what);
  }
  // n more nodes under the innermost open collection (or at the top), every count bounded.
  void add(const YAML::Mark& mark, std::size_t n) {
    total_ = std::min(total_ + n, limits_.max_nodes + 1);
    for (auto& o : open_) o.size = std::min(o.size + n, limits_.max_nodes + 1);
    if (total_ > limits_.max_nodes)
      fail(mark, "more than " + std::to_string(limits_.max_nodes) +
                     " nodes with aliases expanded (aliases that multiply, as in a billion-laughs file?)");
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    add(mark, 1);
    if (anchor != YAML::NullAnchor) sizes_[anchor] = 1;
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (static_cast<int>(open_.size()) >= limits_.max_depth)
      fail(mark, "nested deeper than " + std::to_string(limits_.max_depth) + " levels");
    add(mark, 1);
    open_.push_back({anchor, 1});
  }
  void close() {
    if (open_.empty()) return;
    const Open done = open_.back();
    open_.pop_back();
    if (done.anchor != YAML::NullAnchor) sizes_[done.anchor] = done.size;
  }

  const fs::path& file_;
  const YamlLimits& limits_;
  std::vector<Open> open_;
  std::map<YAML::anchor_t, std::size_t> sizes_;  // finished anchored nodes, aliases expanded
  std::size_t total_ = 0;
};

[[noreturn]] void parse_error(const fs::path& file, const YAML::Exception& e) {
  throw std::invalid_argument(file.string() + ":" + std::to_string(std::max(0, e.mark.line) + 1) + ": " + e.msg);
}

}  // namespace

YAML::Node parse_yaml_bounded(const std::string& text, const fs::path& file, const YamlLimits& limits) {
  if (text.size() > limits.max_bytes)
    throw std::invalid_argument(file.string() + ": " + std::to_string(text.size()) + " bytes: larger than the " +
                                std::to_string(limits.max_bytes) + " bytes a YAML input may hold");
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    Bounds bounds(file, limits);
    parser.HandleNextDocument(bounds);  // the first document: what YAML::Load builds
  } catch (const YAML::Exception& e) {
    parse_error(file, e);
  }
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    parse_error(file, e);
  }
}

std::string read_bounded_file(const fs::path& file, std::size_t max_bytes) {
  auto too_large = [&](std::uintmax_t size, bool at_least) {
    return std::invalid_argument(file.string() + ": " + (at_least ? "more than " : "") + std::to_string(size) +
                                 " bytes: larger than the " + std::to_string(max_bytes) + " bytes a YAML input may hold");
  };
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (!ec && size > max_bytes) throw too_large(size, false);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file.string() + ": cannot read");
  std::string text;
  std::vector<char> chunk(64 * 1024);
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes) throw too_large(max_bytes, true);
  }
  if (in.bad()) throw std::invalid_argument(file.string() + ": cannot read");
  return text;
}

YAML::Node load_yaml_bounded(const fs::path& file, const YamlLimits& limits) {
  return parse_yaml_bounded(read_bounded_file(file, limits.max_bytes), file, limits);
}

}  // namespace pgt::eval
