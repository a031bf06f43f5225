#include "sim/scenery.h"

#include <expat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>

namespace pgt::sim {
namespace {

namespace fs = std::filesystem;

// One expat pass over a file; on_start gets each element's name, attributes and line.
template <class OnStart>
void parse_xml(const fs::path& file, OnStart on_start) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneryError(file.string() + ": cannot be read");
  struct Context {
    OnStart* on_start;
    XML_Parser parser;
    std::string error;  // from on_start, re-thrown outside expat's C frames
  };
  std::unique_ptr<std::remove_pointer_t<XML_Parser>, decltype(&XML_ParserFree)> parser(XML_ParserCreate(nullptr),
                                                                                       &XML_ParserFree);
  if (!parser) throw SceneryError(file.string() + ": cannot start an XML parser");
  Context context{&on_start, parser.get(), {}};
  XML_SetUserData(parser.get(), &context);
  XML_SetStartElementHandler(parser.get(), [](void* data, const XML_Char* name, const XML_Char** atts) {
    auto* c = static_cast<Context*>(data);
    if (!c->error.empty()) return;
    std::map<std::string, std::string> attributes;
    for (int i = 0; atts[i] && atts[i + 1]; i += 2) attributes[atts[i]] = atts[i + 1];
    try {
      (*c->on_start)(std::string(name), attributes, static_cast<long>(XML_GetCurrentLineNumber(c->parser)));
    } catch (const SceneryError& e) {
      c->error = e.what();
      XML_StopParser(c->parser, XML_FALSE);
    }
  });
  char buffer[1 << 16];
  while (true) {
    in.read(buffer, sizeof buffer);
    const auto n = static_cast<int>(in.gcount());
    const bool last = n < static_cast<int>(sizeof buffer);
    if (XML_Parse(parser.get(), buffer, n, last) == XML_STATUS_ERROR) {
      if (!context.error.empty()) throw SceneryError(context.error);
      throw SceneryError(file.string() + ":" + std::to_string(XML_GetCurrentLineNumber(parser.get())) +
                         ": not well-formed XML (" + XML_ErrorString(XML_GetErrorCode(parser.get())) + ")");
    }
    if (last) break;
  }
  if (!context.error.empty()) throw SceneryError(context.error);
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

}  // namespace

std::optional<double> default_polygon_height_m(const std::string& type) {
  std::string category = type.substr(0, type.find('.'));
  std::transform(category.begin(), category.end(), category.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (category == "building") return 8.0;
  if (category == "shop") return 6.0;
  return std::nullopt;
}

std::optional<double> parse_height_m(const std::string& text) {
  const std::string t = trim(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || !std::isfinite(value) || !(value > 0)) return std::nullopt;
  return value;
}

HeightAttributes read_height_attributes(const std::vector<fs::path>& files) {
  HeightAttributes out;
  for (const fs::path& file : files) {
    parse_xml(file, [&](const std::string& name, const std::map<std::string, std::string>& a, long line) {
      if (name != "poly" && name != "poi") return;
      const auto height = a.find("height");
      const auto id = a.find("id");
      if (height == a.end() || id == a.end()) return;
      const auto value = parse_height_m(height->second);
      if (!value)
        throw SceneryError(file.string() + ":" + std::to_string(line) + ": <" + name + " id=\"" + id->second +
                           "\">: height '" + height->second + "' is not a number > 0 (metres)");
      (name == "poly" ? out.polygons : out.pois)[id->second] = *value;
    });
  }
  return out;
}

std::vector<fs::path> sumocfg_files(const fs::path& sumocfg, const std::vector<std::string>& options) {
  std::vector<fs::path> files;
  parse_xml(sumocfg, [&](const std::string& name, const std::map<std::string, std::string>& a, long) {
    if (std::find(options.begin(), options.end(), name) == options.end()) return;
    const auto value = a.find("value");
    if (value == a.end()) return;
    // SUMO separates file lists by commas (and accepts spaces around them).
    std::string list = value->second;
    std::size_t start = 0;
    while (start <= list.size()) {
      const std::size_t comma = std::min(list.find(',', start), list.size());
      const std::string item = trim(list.substr(start, comma - start));
      if (!item.empty()) files.push_back(fs::path(item).is_absolute() ? fs::path(item) : sumocfg.parent_path() / item);
      start = comma + 1;
    }
  });
  return files;
}

std::vector<fs::path> xml_includes(const fs::path& file) {
  std::vector<fs::path> out;
  parse_xml(file, [&](const std::string& name, const std::map<std::string, std::string>& a, long) {
    if (name != "include") return;
    const auto href = a.find("href");
    if (href == a.end() || trim(href->second).empty()) return;
    const fs::path path(trim(href->second));
    out.push_back(path.is_absolute() ? path : file.parent_path() / path);
  });
  return out;
}

std::vector<fs::path> sumocfg_additional_files(const fs::path& sumocfg) {
  return sumocfg_files(sumocfg, {"additional-files"});
}

std::vector<int> Scenery::keys() const {
  std::vector<int> out;
  out.reserve(polygons.size() + poles.size());
  for (const auto& p : polygons) out.push_back(p.key);
  for (const auto& p : poles) out.push_back(p.key);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace pgt::sim
