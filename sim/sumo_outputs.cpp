#include "sim/sumo_outputs.h"
#include "sim/sumo_staging.h"
#include "sim/xml_stream.h"

#include <expat.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <utility>

namespace pgt::sim {
namespace {

namespace fs = std::filesystem;

// Where each set option was first seen, for the message of a refused one.
struct SetOption {
  const SumoWritingOption* option;
  long line;
};

// The table entry of `name` (an option name or one of its synonyms); nullptr when it writes nothing.
const SumoWritingOption* writing_option(const std::string& name) {
  static const std::map<std::string, const SumoWritingOption*> by_name = [] {
    std::map<std::string, const SumoWritingOption*> m;
    for (const auto& o : sumo_writing_options()) {
      m[o.name] = &o;
      for (const char* s : o.synonyms) m[s] = &o;
    }
    return m;
  }();
  const auto it = by_name.find(name);
  return it == by_name.end() ? nullptr : it->second;
}

// SUMO's configuration reader (OptionsLoader) sets an option from any element of that name, at any
// depth, from its non-empty `value` or `v` attribute or from its text. Every element that sets one,
// by name (as written: a synonym stays a synonym) and line.
std::vector<std::pair<std::string, long>> options_set_in(const fs::path& sumocfg) {
  std::ifstream in(sumocfg, std::ios::binary);
  if (!in) throw std::runtime_error(sumocfg.string() + ": cannot be read");
  struct Context {
    XML_Parser parser;
    std::vector<std::pair<std::string, long>> found;
    std::string open;  // the element open and not yet counted ("": none)
    long open_line = 0;
    std::string text;
  };
  std::unique_ptr<std::remove_pointer_t<XML_Parser>, decltype(&XML_ParserFree)> parser(XML_ParserCreate(nullptr),
                                                                                       &XML_ParserFree);
  if (!parser) throw std::runtime_error(sumocfg.string() + ": cannot start an XML parser");
  Context context{parser.get(), {}, {}, 0, {}};
  XML_SetUserData(parser.get(), &context);
  XML_SetElementHandler(
      parser.get(),
      [](void* data, const XML_Char* name, const XML_Char** atts) {
        auto* c = static_cast<Context*>(data);
        c->open = name;
        c->text.clear();
        c->open_line = static_cast<long>(XML_GetCurrentLineNumber(c->parser));
        for (int i = 0; atts[i] && atts[i + 1]; i += 2) {
          const std::string key = atts[i];
          if ((key == "value" || key == "v") && *atts[i + 1]) {
            c->found.emplace_back(c->open, c->open_line);
            c->open.clear();  // counted once
            return;
          }
        }
      },
      [](void* data, const XML_Char*) {
        auto* c = static_cast<Context*>(data);
        if (!c->open.empty() && c->text.find_first_not_of(" \t\r\n") != std::string::npos)
          c->found.emplace_back(c->open, c->open_line);
        c->open.clear();
      });
  XML_SetCharacterDataHandler(parser.get(), [](void* data, const XML_Char* s, int n) {
    auto* c = static_cast<Context*>(data);
    if (!c->open.empty()) c->text.append(s, static_cast<std::size_t>(n));
  });
  parse_xml_stream(parser.get(), in, sumocfg);
  return context.found;
}

// The writing options that `sumocfg` sets.
std::vector<SetOption> writing_options_in(const fs::path& sumocfg) {
  std::vector<SetOption> out;
  for (const auto& [name, line] : options_set_in(sumocfg))
    if (const SumoWritingOption* option = writing_option(name)) out.push_back({option, line});
  return out;
}

// The option a command-line argument names ("--tripinfo-output", "--tripinfo=x", "-l"), or "".
std::string option_name(const std::string& arg, bool& value_attached) {
  value_attached = false;
  if (arg.size() > 2 && arg.compare(0, 2, "--") == 0) {
    const auto eq = arg.find('=');
    value_attached = eq != std::string::npos;
    return arg.substr(2, value_attached ? eq - 2 : std::string::npos);
  }
  if (arg.size() == 2 && arg[0] == '-') return arg.substr(1);
  return {};
}

}  // namespace

const std::vector<SumoWritingOption>& sumo_writing_options() {
  using S = SumoSilence;
  static const std::vector<SumoWritingOption> table = {
      // Configuration: SUMO writes the file and stops instead of simulating.
      {"save-configuration", {"C", "save-config"}, S::kRefuse},
      {"save-template", {}, S::kRefuse},
      {"save-schema", {}, S::kRefuse},
      // Output.
      {"output-prefix", {}, S::kEmpty},  // a prefix could lead relative outputs anywhere
      {"netstate-dump", {"ndump", "netstate", "netstate-output"}, S::kDevNull},
      {"emission-output", {}, S::kDevNull},
      {"battery-output", {}, S::kDevNull},
      {"elechybrid-output", {}, S::kDevNull},
      {"chargingstations-output", {}, S::kDevNull},
      {"overheadwiresegments-output", {}, S::kDevNull},
      {"substations-output", {}, S::kDevNull},
      {"fcd-output", {}, S::kDevNull},
      {"full-output", {}, S::kDevNull},
      {"queue-output", {}, S::kDevNull},
      {"vtk-output", {}, S::kScratch},
      {"amitran-output", {}, S::kDevNull},
      {"summary-output", {"summary"}, S::kDevNull},
      {"person-summary-output", {}, S::kDevNull},
      {"tripinfo-output", {"tripinfo"}, S::kDevNull},
      {"vehroute-output", {"vehroutes"}, S::kDevNull},
      {"personroute-output", {"personroutes"}, S::kDevNull},
      {"link-output", {}, S::kDevNull},
      {"railsignal-block-output", {}, S::kDevNull},
      {"bt-output", {}, S::kDevNull},
      {"lanechange-output", {}, S::kDevNull},
      {"stop-output", {}, S::kDevNull},
      {"collision-output", {}, S::kDevNull},
      {"edgedata-output", {}, S::kDevNull},
      {"lanedata-output", {}, S::kDevNull},
      {"statistic-output", {"statistics-output"}, S::kDevNull},
      {"save-state.times", {}, S::kEmpty},
      {"save-state.period", {}, S::kNoPeriod},
      // Routing, devices.
      {"device.rerouting.output", {}, S::kDevNull},
      {"device.taxi.dispatch-algorithm.output", {}, S::kDevNull},
      {"device.taxi.idle-algorithm.output", {}, S::kDevNull},
      {"device.ssm.file", {}, S::kDevNull, true},
      {"device.toc.file", {}, S::kDevNull, true},
      // Report.
      {"log", {"l", "log-file"}, S::kDevNull},
      {"message-log", {}, S::kDevNull},
      {"error-log", {}, S::kBench},
      // GUI testing (read by sumo as well).
      {"gui-testing.setting-output", {}, S::kDevNull},
  };
  return table;
}

std::vector<std::string> silenced_sumo_options(const fs::path& sumocfg, const std::vector<std::string>& extra,
                                               const fs::path& scratch) {
  std::set<const SumoWritingOption*> set;
  for (const SetOption& found : writing_options_in(sumocfg)) {
    if (found.option->silence == SumoSilence::kRefuse)
      throw std::runtime_error(sumocfg.string() + ":" + std::to_string(found.line) + ": <" + found.option->name +
                               ">: SUMO would write that file and stop; the bench runs SUMO for its state and writes "
                               "no SUMO output (remove the option)");
    set.insert(found.option);
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < extra.size(); ++i) {
    bool attached = false;
    const SumoWritingOption* option = writing_option(option_name(extra[i], attached));
    if (!option) {
      out.push_back(extra[i]);
      continue;
    }
    set.insert(option);
    if (!attached) ++i;  // its value
  }
  for (const auto& option : sumo_writing_options()) {
    if (!option.always && !set.count(&option)) continue;
    const std::string flag = std::string("--") + option.name;
    switch (option.silence) {
      case SumoSilence::kDevNull: out.insert(out.end(), {flag, "/dev/null"}); break;
      case SumoSilence::kScratch: out.insert(out.end(), {flag, (scratch / option.name).string()}); break;
      case SumoSilence::kEmpty: out.insert(out.end(), {flag, ""}); break;
      case SumoSilence::kNoPeriod: out.insert(out.end(), {flag, "-1"}); break;
      case SumoSilence::kBench:
      case SumoSilence::kRefuse: break;  // kRefuse from extra options: validate(SimulationConfig) refuses them
    }
  }
  return out;
}

bool sumo_option_set(const fs::path& sumocfg, const std::vector<std::string>& extra,
                     const std::vector<std::string>& names) {
  const auto named = [&](const std::string& name) { return std::find(names.begin(), names.end(), name) != names.end(); };
  for (const std::string& arg : extra) {
    bool attached = false;
    if (named(option_name(arg, attached))) return true;
  }
  for (const auto& [name, line] : options_set_in(sumocfg))
    if (named(name)) return true;
  return false;
}

void check_sumo_outputs(const fs::path& sumocfg) {
  silenced_sumo_options(sumocfg, {}, {});
  outputs_in_sumo_inputs(sumocfg);  // what the input files would make unreadable or unsafe to stage
}

}  // namespace pgt::sim
