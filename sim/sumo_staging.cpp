#include "sim/sumo_staging.h"

#include <expat.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>

#include "sim/xml_stream.h"

namespace pgt::sim {
namespace {

namespace fs = std::filesystem;

// Elements whose attribute names a file SUMO writes (SUMO 1.15's additional_file.xsd and its
// handlers: detectors, meandata, probes, calibrators, the traffic lights' timed events).
const std::map<std::string, std::string>& output_attributes() {
  static const std::map<std::string, std::string> table = {
      {"e1Detector", "file"},         {"inductionLoop", "file"},    {"instantInductionLoop", "file"},
      {"e2Detector", "file"},         {"laneAreaDetector", "file"}, {"e3Detector", "file"},
      {"entryExitDetector", "file"},  {"edgeData", "file"},         {"laneData", "file"},
      {"edgeRelation", "file"},       {"routeProbe", "file"},       {"vTypeProbe", "file"},
      {"calibrator", "output"},       {"mesoCalibrator", "output"}, {"timedEvent", "dest"},
  };
  return table;
}

// Attributes that name a file SUMO reads, relative to the file they are in: made absolute in a
// staged copy (which lives elsewhere). `file` counts on any element but the output ones above.
bool input_attribute(const std::string& attribute) {
  return attribute == "href" || attribute == "file" || attribute == "edgesFile" || attribute == "imgFile" ||
         attribute == "osgFile";
}

bool writes_nothing(const std::string& value) {
  const auto first = value.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return true;  // empty: SUMO writes nothing (or refuses it)
  const std::string v = value.substr(first, value.find_last_not_of(" \t\r\n") - first + 1);
  return v == "NUL" || v == "nul" || v == "/dev/null";
}

// A device's file as a vehicle's, type's or person's param: device.ssm.file, device.toc.file, and
// any other device.<name>.file or .output.
bool device_output_key(const std::string& key) {
  if (key.rfind("device.", 0) != 0) return false;
  auto ends = [&](const std::string& tail) {
    return key.size() > tail.size() && key.compare(key.size() - tail.size(), tail.size(), tail) == 0;
  };
  return ends(".file") || ends(".output");
}

std::string escape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\n': out += "&#10;"; break;
      case '\r': out += "&#13;"; break;
      case '\t': out += "&#9;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string trimmed(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

fs::path absolute_from(const fs::path& base_dir, const std::string& value) {
  const fs::path p(trimmed(value));
  return (p.is_absolute() ? p : base_dir / p).lexically_normal();
}

// One pass of expat over `file`: reports every output and include; when `out` is given, writes
// the rewritten document there (outputs to /dev/null, relative inputs absolute, includes through
// `include_target`).
struct Pass {
  fs::path file;
  std::ostream* out = nullptr;
  std::function<std::string(const fs::path&)> include_target;
  std::vector<NamedOutput> outputs;
  std::vector<std::pair<long, fs::path>> includes;
  std::vector<std::string> open;  // element names, outermost first
  XML_Parser parser = nullptr;
  std::string refused;  // a reason to stop, set inside a handler

  long line() const { return static_cast<long>(XML_GetCurrentLineNumber(parser)); }
  std::string where() const { return file.string() + ":" + std::to_string(line()); }

  void start(const std::string& name, const XML_Char** atts) {
    std::vector<std::pair<std::string, std::string>> a;
    for (int i = 0; atts[i] && atts[i + 1]; i += 2) a.emplace_back(atts[i], atts[i + 1]);
    const fs::path dir = file.parent_path();
    const auto output = output_attributes().find(name);
    std::string key;
    for (const auto& [k, v] : a)
      if (k == "key") key = v;
    const bool param_output =
        name == "param" && (device_output_key(key) || (key == "file" && !open.empty() && open.back() == "tlLogic"));
    for (auto& [k, v] : a) {
      const bool is_output =
          (output != output_attributes().end() && k == output->second) || (param_output && k == "value");
      if (is_output) {
        if (writes_nothing(v)) continue;
        outputs.push_back({file, line(), param_output ? "param key=\"" + key + "\"" : name, k, v});
        v = "/dev/null";
      } else if (name == "include" && k == "href" && !trimmed(v).empty()) {
        const fs::path target = absolute_from(dir, v);
        includes.emplace_back(line(), target);
        if (out && include_target) v = include_target(target);
      } else if (input_attribute(k) && !trimmed(v).empty() && out) {
        v = absolute_from(dir, v).string();
      }
    }
    open.push_back(name);
    if (!out) return;
    *out << '<' << name;
    for (const auto& [k, v] : a) *out << ' ' << k << "=\"" << escape(v) << '"';
    *out << '>';
  }
  void end(const std::string& name) {
    if (!open.empty()) open.pop_back();
    if (out) *out << "</" << name << '>';
  }
};

// A DTD or entity outside the file would make SUMO's reader (Xerces) read a file this pass does not
// see (its elements, options or default attribute values): noted in the context's `refused`, which
// the caller throws once XML_Parse returns. Context has `parser`, `file` and `refused`.
template <typename Context>
void forbid_external(XML_Parser parser) {
  XML_SetStartDoctypeDeclHandler(parser, [](void* d, const XML_Char*, const XML_Char* sysid, const XML_Char*, int) {
    auto* c = static_cast<Context*>(d);
    if (sysid && c->refused.empty())
      c->refused = c->file.string() + ":" + std::to_string(XML_GetCurrentLineNumber(c->parser)) + ": <!DOCTYPE ... \"" +
                   std::string(sysid) + "\">: an external DTD is not read by the bench (SUMO would read it unchecked; remove it)";
  });
  XML_SetEntityDeclHandler(parser, [](void* d, const XML_Char* name, int, const XML_Char*, int, const XML_Char*,
                                      const XML_Char* sysid, const XML_Char*, const XML_Char*) {
    auto* c = static_cast<Context*>(d);
    if (sysid && c->refused.empty())
      c->refused = c->file.string() + ":" + std::to_string(XML_GetCurrentLineNumber(c->parser)) + ": <!ENTITY " + name +
                   " SYSTEM \"" + sysid + "\">: an external entity is not read by the bench (SUMO would read that file "
                   "unchecked; use <include href=...>)";
  });
}

void run_pass(Pass& pass) {
  std::ifstream in(pass.file, std::ios::binary);
  if (!in) throw std::runtime_error(pass.file.string() + ": cannot be read");
  std::unique_ptr<std::remove_pointer_t<XML_Parser>, decltype(&XML_ParserFree)> parser(XML_ParserCreate(nullptr),
                                                                                       &XML_ParserFree);
  if (!parser) throw std::runtime_error(pass.file.string() + ": cannot start an XML parser");
  pass.parser = parser.get();
  XML_SetUserData(parser.get(), &pass);
  XML_SetElementHandler(
      parser.get(),
      [](void* d, const XML_Char* name, const XML_Char** atts) { static_cast<Pass*>(d)->start(name, atts); },
      [](void* d, const XML_Char* name) { static_cast<Pass*>(d)->end(name); });
  XML_SetCharacterDataHandler(parser.get(), [](void* d, const XML_Char* s, int n) {
    auto* p = static_cast<Pass*>(d);
    if (!p->out) return;
    std::string text(s, static_cast<std::size_t>(n));
    for (char c : text) {
      if (c == '&') *p->out << "&amp;";
      else if (c == '<') *p->out << "&lt;";
      else if (c == '>') *p->out << "&gt;";
      else if (c == '\r') *p->out << "&#13;";
      else *p->out << c;
    }
  });
  forbid_external<Pass>(parser.get());
  if (pass.out) *pass.out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  parse_xml_stream(parser.get(), in, pass.file, &pass.refused);
  if (pass.out) *pass.out << "\n";
}

// SUMO's options that load files whose elements can name outputs, with their synonyms.
struct InputOption {
  const char* name;
  std::vector<const char*> synonyms;
  bool list;  // a comma-separated list
};
const std::vector<InputOption>& input_options() {
  static const std::vector<InputOption> options = {
      {"net-file", {"n", "net"}, false},
      {"route-files", {"r", "routes"}, true},
      {"additional-files", {"a", "additional"}, true},
      {"load-state", {}, true},
  };
  return options;
}

const InputOption* input_option(const std::string& name) {
  for (const auto& o : input_options()) {
    if (name == o.name) return &o;
    for (const char* s : o.synonyms)
      if (name == s) return &o;
  }
  return nullptr;
}

std::vector<fs::path> split_files(const InputOption& option, const std::string& value, const fs::path& base) {
  std::vector<std::string> items;
  if (option.list) {
    std::size_t start = 0;
    while (start <= value.size()) {
      const std::size_t comma = std::min(value.find(',', start), value.size());
      items.push_back(trimmed(value.substr(start, comma - start)));
      start = comma + 1;
    }
  } else {
    items.push_back(trimmed(value));
  }
  std::vector<fs::path> files;
  for (const auto& item : items)
    if (!item.empty()) files.push_back(absolute_from(base, item));
  return files;
}

// The configuration's values of the input options (SUMO's reader: any element of the option's name
// or synonym, at any depth, from `value`, `v` or its text; the last one set counts), relative to
// the configuration's folder.
std::map<const InputOption*, std::vector<fs::path>> configured_inputs(const fs::path& sumocfg) {
  std::map<const InputOption*, std::vector<fs::path>> found;
  std::ifstream in(sumocfg, std::ios::binary);
  if (!in) throw std::runtime_error(sumocfg.string() + ": cannot be read");
  struct Context {
    XML_Parser parser;
    fs::path file;
    std::string refused;
    const fs::path* base;
    std::map<const InputOption*, std::vector<fs::path>>* found;
    const InputOption* open = nullptr;
    std::string text;
  };
  std::unique_ptr<std::remove_pointer_t<XML_Parser>, decltype(&XML_ParserFree)> parser(XML_ParserCreate(nullptr),
                                                                                       &XML_ParserFree);
  if (!parser) throw std::runtime_error(sumocfg.string() + ": cannot start an XML parser");
  const fs::path base = fs::absolute(sumocfg).parent_path();
  Context context{parser.get(), sumocfg, {}, &base, &found, nullptr, {}};
  forbid_external<Context>(parser.get());
  XML_SetUserData(parser.get(), &context);
  XML_SetElementHandler(
      parser.get(),
      [](void* data, const XML_Char* name, const XML_Char** atts) {
        auto* c = static_cast<Context*>(data);
        c->open = input_option(name);
        c->text.clear();
        if (!c->open) return;
        for (int i = 0; atts[i] && atts[i + 1]; i += 2) {
          const std::string key = atts[i];
          if (key == "value" || key == "v") {
            (*c->found)[c->open] = split_files(*c->open, atts[i + 1], *c->base);
            c->open = nullptr;
            return;
          }
        }
      },
      [](void* data, const XML_Char*) {
        auto* c = static_cast<Context*>(data);
        if (c->open && !trimmed(c->text).empty()) (*c->found)[c->open] = split_files(*c->open, c->text, *c->base);
        c->open = nullptr;
      });
  XML_SetCharacterDataHandler(parser.get(), [](void* data, const XML_Char* s, int n) {
    auto* c = static_cast<Context*>(data);
    if (c->open) c->text.append(s, static_cast<std::size_t>(n));
  });
  parse_xml_stream(parser.get(), in, sumocfg, &context.refused);
  return found;
}

// The option an extra argument names ("--additional-files", "--additional-files=x", "-a"), or "".
std::string option_name(const std::string& arg, bool& attached, std::string& value) {
  attached = false;
  if (arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
    const auto eq = arg.find('=');
    attached = eq != std::string::npos;
    if (attached) value = arg.substr(eq + 1);
    return arg.substr(2, attached ? eq - 2 : std::string::npos);
  }
  if (arg.size() == 2 && arg[0] == '-') return arg.substr(1);
  return {};
}

constexpr int kMaxIncludeDepth = 64;

// Reads every file once (memoised), follows includes, and stages what needs it.
class Stager {
 public:
  explicit Stager(fs::path staging) : staging_(std::move(staging)) {}

  // The path SUMO should read for `file`: itself, or its staged copy. `via` names the include that
  // led here, for messages.
  std::string resolve(const fs::path& file, const std::string& via = {}) {
    const fs::path key = file.lexically_normal();
    if (const auto it = done_.find(key); it != done_.end()) return it->second;
    if (std::find(stack_.begin(), stack_.end(), key) != stack_.end())
      throw std::runtime_error(via + ": includes " + key.string() +
                               ", which includes it again (SUMO would include without end)");
    if (static_cast<int>(stack_.size()) >= kMaxIncludeDepth)
      throw std::runtime_error(via + ": includes nested deeper than " + std::to_string(kMaxIncludeDepth) + " files");
    std::error_code ec;
    if (!fs::is_regular_file(key, ec)) {  // SUMO names a missing input itself
      done_[key] = key.string();
      return key.string();
    }
    stack_.push_back(key);
    Pass scan;
    scan.file = key;
    run_pass(scan);
    for (const auto& o : scan.outputs) outputs_.push_back(o);
    bool stage = !scan.outputs.empty();
    std::map<fs::path, std::string> targets;
    for (const auto& [line, included] : scan.includes) {
      const std::string target = resolve(included, key.string() + ":" + std::to_string(line) + ": <include href>");
      targets[included] = target;
      if (target != included.string()) stage = true;
    }
    stack_.pop_back();
    std::string result = key.string();
    if (stage && !staging_.empty()) {
      fs::create_directories(staging_, ec);
      if (ec) throw std::runtime_error(staging_.string() + ": cannot create the staging folder: " + ec.message());
      const fs::path copy = staging_ / (std::to_string(++count_) + "_" + key.filename().string());
      std::ofstream out(copy, std::ios::binary);
      Pass rewrite;
      rewrite.file = key;
      rewrite.out = &out;
      rewrite.include_target = [&](const fs::path& included) { return targets.at(included); };
      run_pass(rewrite);
      out.close();
      if (!out) throw std::runtime_error(copy.string() + ": cannot write the staged copy of " + key.string());
      result = copy.string();
    }
    done_[key] = result;
    return result;
  }

  const std::vector<NamedOutput>& outputs() const { return outputs_; }

 private:
  fs::path staging_;
  std::map<fs::path, std::string> done_;
  std::vector<fs::path> stack_;
  std::vector<NamedOutput> outputs_;
  int count_ = 0;
};

// The files SUMO reads per input option.
struct Inputs {
  std::map<const InputOption*, std::vector<fs::path>> files;
};

Inputs effective_inputs(const fs::path& sumocfg, const std::vector<std::string>& extra) {
  Inputs inputs;
  inputs.files = configured_inputs(sumocfg);
  const fs::path cwd = fs::current_path();
  for (std::size_t i = 0; i < extra.size(); ++i) {
    bool attached = false;
    std::string value;
    const InputOption* option = input_option(option_name(extra[i], attached, value));
    if (!option) continue;
    if (!attached) {
      if (i + 1 >= extra.size()) break;
      value = extra[++i];
    }
    inputs.files[option] = split_files(*option, value, cwd);  // the command line overrides the file
  }
  return inputs;
}

}  // namespace

std::vector<NamedOutput> outputs_named_in(const fs::path& file) {
  Pass scan;
  scan.file = file;
  run_pass(scan);
  return scan.outputs;
}

std::vector<std::string> staged_sumo_inputs(const fs::path& sumocfg, const std::vector<std::string>& extra,
                                            const fs::path& staging) {
  const Inputs inputs = effective_inputs(sumocfg, extra);
  Stager stager(staging);
  std::vector<std::pair<const InputOption*, std::string>> replaced;
  for (const auto& option : input_options()) {
    const auto it = inputs.files.find(&option);
    if (it == inputs.files.end()) continue;
    std::string list;
    bool staged = false;
    for (const fs::path& file : it->second) {
      const std::string target = stager.resolve(file, sumocfg.string() + ": <" + option.name + ">");
      staged = staged || target != file.string();
      list += (list.empty() ? "" : ",") + target;
    }
    if (staged) replaced.emplace_back(&option, list);
  }
  if (replaced.empty() || staging.empty()) return extra;
  std::vector<std::string> out;
  for (std::size_t i = 0; i < extra.size(); ++i) {
    bool attached = false;
    std::string value;
    const InputOption* option = input_option(option_name(extra[i], attached, value));
    const bool drop = option && std::any_of(replaced.begin(), replaced.end(),
                                            [&](const auto& r) { return r.first == option; });
    if (!drop) {
      out.push_back(extra[i]);
      continue;
    }
    if (!attached) ++i;
  }
  for (const auto& [option, list] : replaced) out.insert(out.end(), {std::string("--") + option->name, list});
  return out;
}

std::vector<NamedOutput> outputs_in_sumo_inputs(const fs::path& sumocfg, const std::vector<std::string>& extra) {
  const Inputs inputs = effective_inputs(sumocfg, extra);
  Stager stager({});
  for (const auto& option : input_options()) {
    const auto it = inputs.files.find(&option);
    if (it == inputs.files.end()) continue;
    for (const fs::path& file : it->second) stager.resolve(file, sumocfg.string() + ": <" + option.name + ">");
  }
  return stager.outputs();
}

}  // namespace pgt::sim
