#include "evaluation/tune/space.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "evaluation/io/text_tools.h"
#include "evaluation/io/yaml_input.h"
#include "evaluation/metrics/metrics.h"
#include "evaluation/pipeline/pipeline.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

// Every message of one space file: "FILE:LINE: KEY: what".
struct Errors {
  fs::path file;
  [[noreturn]] void fail(int line, const std::string& key, const std::string& what) const {
    throw ScenarioError(file.string() + ":" + std::to_string(line) + ": " + key + ": " + what);
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    fail(line_of(node), key, what);
  }
};

std::string scalar_text(const YAML::Node& node) { return node.IsScalar() ? node.Scalar() : std::string(); }

double number(const Errors& e, const YAML::Node& node, const std::string& key) {
  if (!node.IsScalar()) e.fail(node, key, "expected a number");
  double value = 0;
  try {
    std::size_t used = 0;
    value = std::stod(node.Scalar(), &used);
    if (used != node.Scalar().size()) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    e.fail(node, key, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) e.fail(node, key, "expected a finite number, got '" + node.Scalar() + "'");
  return value;
}

// The entries of a block mapping, with a repeated key refused (yaml-cpp keeps both).
std::vector<std::pair<YAML::Node, YAML::Node>> entries(const Errors& e, const YAML::Node& map, const std::string& where) {
  if (!map.IsMap()) e.fail(map, where, "expected a mapping");
  std::vector<std::pair<YAML::Node, YAML::Node>> out;
  std::map<std::string, int> seen;
  for (const auto& entry : map) {
    if (!entry.first.IsScalar()) e.fail(entry.first, where, "expected a plain key");
    const std::string key = entry.first.Scalar();
    const auto [it, fresh] = seen.emplace(key, line_of(entry.first));
    if (!fresh) e.fail(entry.first, where.empty() ? key : where + "." + key, "given twice (first on line " + std::to_string(it->second) + ")");
    out.emplace_back(entry.first, entry.second);
  }
  return out;
}

MetricRef parse_metric(const Errors& e, const YAML::Node& node, const std::string& where) {
  if (!node.IsScalar() || node.Scalar().empty()) e.fail(node, where, "expected a metric name (SCENARIO/KEY or KEY)");
  MetricRef m;
  m.text = node.Scalar();
  m.line = line_of(node);
  const auto slash = m.text.find('/');
  if (slash == std::string::npos) {
    m.key = m.text;
  } else {
    m.scenario = m.text.substr(0, slash);
    m.key = m.text.substr(slash + 1);
    if (m.scenario.empty() || m.key.empty() || m.key.find('/') != std::string::npos)
      e.fail(node, where, "'" + m.text + "': expected SCENARIO/KEY");
  }
  // The metric keys a run writes: the same list a scenario's checks are held to.
  CheckSpec probe;
  probe.metric = m.key;
  probe.line = m.line;
  if (validate(probe)) e.fail(node, where, "unknown metric '" + m.key + "' (see docs/outputs.md)");
  return m;
}

TuneParameter parse_parameter(const Errors& e, const YAML::Node& key_node, const YAML::Node& body) {
  TuneParameter p;
  p.key = key_node.Scalar();
  p.line = line_of(key_node);
  if (!body.IsMap()) e.fail(key_node, p.key, "expected { min: A, max: B } or { values: [...] }");
  std::optional<double> min, max;
  std::string scale = "linear", type;
  bool has_values = false;
  for (const auto& [k, v] : entries(e, body, p.key)) {
    const std::string name = k.Scalar();
    if (name == "min") min = number(e, v, p.key + ".min");
    else if (name == "max") max = number(e, v, p.key + ".max");
    else if (name == "scale") scale = scalar_text(v);
    else if (name == "type") type = scalar_text(v);
    else if (name == "values") {
      has_values = true;
      if (!v.IsSequence() || v.size() == 0) e.fail(v, p.key + ".values", "expected a non-empty list");
      std::set<std::string> seen;
      for (const auto& item : v) {
        if (!item.IsScalar() || item.Scalar().empty()) e.fail(item, p.key + ".values", "expected plain values");
        if (!seen.insert(item.Scalar()).second) e.fail(item, p.key + ".values", "'" + item.Scalar() + "' given twice");
        p.values.push_back(item.Scalar());
      }
    } else {
      e.fail(k, p.key + "." + name, "unknown key (expected min, max, scale, type or values)");
    }
  }
  if (scale != "linear" && scale != "log") e.fail(body, p.key + ".scale", "expected linear or log, got '" + scale + "'");
  if (!type.empty() && type != "real" && type != "int" && type != "choice")
    e.fail(body, p.key + ".type", "expected real, int or choice, got '" + type + "'");
  if (has_values) {
    if (min || max || scale != "linear" || (!type.empty() && type != "choice"))
      e.fail(body, p.key, "values: lists the choices; it goes without min, max, scale or a numeric type");
    p.kind = TuneParameter::Kind::choice;
    return p;
  }
  if (type == "choice") e.fail(body, p.key, "type: choice needs values: [...]");
  if (!min || !max) e.fail(body, p.key, "needs min and max (or values: [...])");
  if (!(*min < *max)) e.fail(body, p.key, "min must be below max");
  p.min = *min;
  p.max = *max;
  p.log_scale = scale == "log";
  if (p.log_scale && p.min <= 0) e.fail(body, p.key + ".min", "a log scale needs min > 0");
  p.kind = type == "int" ? TuneParameter::Kind::integer : TuneParameter::Kind::real;
  // Where each bound was written, for the messages below.
  YAML::Node min_node, max_node;
  for (const auto& [k, v] : entries(e, body, p.key)) {
    if (k.Scalar() == "min") min_node = v;
    if (k.Scalar() == "max") max_node = v;
  }
  if (p.kind == TuneParameter::Kind::integer) {
    // Integers are drawn as doubles and rounded (value_at): beyond 2^53 a double holds no whole
    // number exactly, and beyond the 64-bit range rounding wraps. Refused, naming the bound.
    constexpr double kLargestExact = 9007199254740992.0;  // 2^53
    for (const auto& [bound, node, name] : {std::tuple{p.min, min_node, "min"}, std::tuple{p.max, max_node, "max"}})
      if (std::abs(bound) > kLargestExact)
        e.fail(node, p.key + "." + name,
               "an int parameter's bound must lie within [-2^53, 2^53] (9007199254740992), got '" + node.Scalar() + "'");
    if (std::floor(p.min) != p.min || std::floor(p.max) != p.max) e.fail(body, p.key, "an int parameter needs whole min and max");
  } else if (!std::isfinite(p.max - p.min)) {
    // max - min overflows: every value between them would be inf or NaN.
    e.fail(max_node, p.key + ".max", "the range from min to max overflows a double (max - min is infinite)");
  }
  return p;
}

std::string table_type(const std::string& key) {
  for (const auto& info : settable_parameters())
    if (info.key == key) return info.type;
  return {};
}

}  // namespace

std::string TuneParameter::value_at(double x) const {
  x = std::clamp(std::isfinite(x) ? x : 0.0, 0.0, 1.0);
  if (kind == Kind::choice) {
    const auto n = values.size();
    return values[std::min(n - 1, static_cast<std::size_t>(x * static_cast<double>(n)))];
  }
  const double v = log_scale ? std::exp(std::log(min) + x * (std::log(max) - std::log(min))) : min + x * (max - min);
  if (kind == Kind::integer) {
    const long long r = std::llround(std::clamp(v, min, max));
    return std::to_string(r);
  }
  std::ostringstream s;
  s << std::setprecision(6) << std::clamp(v, min, max);
  return s.str();
}

TuneSpace read_space_file(const fs::path& file) {
  // A device or a FIFO would be read without end (or block): refused as --params files are.
  if (auto problem = file_problem(file)) throw ScenarioError(file.string() + ": " + *problem);
  try {
    return parse_space(read_bounded_file(file), file);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(e.what());
  }
}

TuneSpace parse_space(const std::string& text, const fs::path& file) {
  const Errors e{file};
  TuneSpace space;
  space.file = file;
  space.text = text;
  YAML::Node root;
  try {
    root = parse_yaml_bounded(space.text, file);  // size, nesting, alias cycles and expansion first
  } catch (const std::invalid_argument& x) {
    throw ScenarioError(x.what());
  }
  if (!root.IsMap()) throw ScenarioError(file.string() + ":" + std::to_string(std::max(1, line_of(root))) +
                                         ": expected the keys parameters, objective, constraints, second_objective");
  bool has_parameters = false, has_objective = false;
  for (const auto& [k, v] : entries(e, root, "")) {
    const std::string name = k.Scalar();
    if (name == "parameters") {
      has_parameters = true;
      for (const auto& [pk, pv] : entries(e, v, "parameters")) space.parameters.push_back(parse_parameter(e, pk, pv));
      if (space.parameters.empty()) e.fail(v, "parameters", "expected at least one parameter");
    } else if (name == "objective") {
      has_objective = true;
      if (!v.IsSequence() || v.size() == 0) e.fail(v, "objective", "expected a list of { metric: ..., weight: ... }");
      for (const auto& item : v) {
        ObjectiveTerm term;
        bool has_metric = false;
        for (const auto& [tk, tv] : entries(e, item, "objective")) {
          if (tk.Scalar() == "metric") term.metric = parse_metric(e, tv, "objective.metric"), has_metric = true;
          else if (tk.Scalar() == "weight") term.weight = number(e, tv, "objective.weight");
          else e.fail(tk, "objective." + tk.Scalar(), "unknown key (expected metric, weight)");
        }
        if (!has_metric) e.fail(item, "objective", "a term needs metric:");
        if (term.weight == 0) e.fail(item, "objective.weight", "must not be 0");
        space.objective.push_back(term);
      }
    } else if (name == "constraints") {
      if (v.IsNull()) continue;
      if (!v.IsSequence()) e.fail(v, "constraints", "expected a list of { metric: ..., min/max: ... }");
      for (const auto& item : v) {
        TuneConstraint c;
        bool has_metric = false;
        for (const auto& [ck, cv] : entries(e, item, "constraints")) {
          if (ck.Scalar() == "metric") c.metric = parse_metric(e, cv, "constraints.metric"), has_metric = true;
          else if (ck.Scalar() == "min") c.min = number(e, cv, "constraints.min");
          else if (ck.Scalar() == "max") c.max = number(e, cv, "constraints.max");
          else e.fail(ck, "constraints." + ck.Scalar(), "unknown key (expected metric, min, max)");
        }
        if (!has_metric) e.fail(item, "constraints", "a constraint needs metric:");
        if (!c.min && !c.max) e.fail(item, "constraints", "a constraint needs min: or max:");
        if (c.min && c.max && *c.min > *c.max) e.fail(item, "constraints", "min is above max");
        space.constraints.push_back(c);
      }
    } else if (name == "second_objective") {
      space.second_objective = parse_metric(e, v, "second_objective");
    } else {
      e.fail(k, name, "unknown key (expected parameters, objective, constraints, second_objective)");
    }
  }
  if (!has_parameters) throw ScenarioError(file.string() + ":1: parameters: missing");
  if (!has_objective) throw ScenarioError(file.string() + ":1: objective: missing");
  return space;
}

std::vector<std::string> load_tuning_scenarios(const TuneSpace& space, const std::vector<fs::path>& scenarios,
                                        const std::vector<Setting>& sets, std::optional<int> frames) {
  const Errors e{space.file};
  // The table's type decides what a key may be: whole numbers for int keys, a list for choices.
  for (const auto& p : space.parameters) {
    const std::string type = table_type(p.key);
    const bool whole = type == "int" || type.rfind("uint", 0) == 0;
    if ((type == "choice" || type == "bool") && p.kind != TuneParameter::Kind::choice)
      e.fail(p.line, p.key, "a " + type + " parameter needs values: [...]");
    if (whole && p.kind == TuneParameter::Kind::real) e.fail(p.line, p.key, "an integer parameter: add type: int");
  }
  std::vector<std::string> names;
  for (const auto& dir : scenarios) {
    Scenario base = load_scenario(dir);
    for (const auto& set : sets) apply_override(base, set);
    if (frames) base.frames = *frames;
    // Every value the search can give: the ends of a range, every choice.
    for (const auto& p : space.parameters) {
      std::vector<std::string> values = p.values;
      if (p.kind != TuneParameter::Kind::choice) values = {p.value_at(0), p.value_at(0.5), p.value_at(1)};
      for (const auto& value : values) {
        Scenario s = base;
        const Setting setting{p.key, value, space.file.string(), p.line};
        apply_override(s, setting);  // an unknown key or a refused value: "FILE:LINE: KEY: what"
        try {
          make_stage_configs(s, s.sumo_seed);
        } catch (const ScenarioError& x) {
          throw ScenarioError(setting.error(std::string("value ") + value + ": " + x.what()));
        }
      }
    }
    names.push_back(base.name);
  }
  auto check_scenario = [&](const MetricRef& m, const std::string& where) {
    if (m.scenario.empty() || std::find(names.begin(), names.end(), m.scenario) != names.end()) return;
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    e.fail(m.line, where, "'" + m.text + "': no scenario named '" + m.scenario + "' among the scenarios given (" + list + ")");
  };
  for (const auto& t : space.objective) check_scenario(t.metric, "objective.metric");
  for (const auto& c : space.constraints) check_scenario(c.metric, "constraints.metric");
  if (space.second_objective) check_scenario(*space.second_objective, "second_objective");
  return names;
}

}  // namespace pgt::eval
