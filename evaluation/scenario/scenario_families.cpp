#include "evaluation/scenario/scenario_families.h"

#include <algorithm>
#include <optional>
#include <stdexcept>

namespace pgt::eval {
namespace {

const std::vector<GeneratorSpec>& generators() {
  static const std::vector<GeneratorSpec> table = {
      {"straight_path",
       "one car on a straight road through a point of its path in the ego frame",
       {{"heading_deg", "135", "[0, 360]", "deg",
         "the target's heading in the ego frame: 0 right, 90 away, 180 left, 270 approaching"},
        {"speed_kmh", "40", "[0, 150]", "km/h", "the target's speed over the ground"},
        {"distance_m", "15", "[1, 100]", "m", "range (z) of the point of its path where the ego sees it"},
        {"offset_m", "auto", "[-20, 20]", "m",
         "lateral position (x) of that point; auto: 0, but 3.5 m to the side that keeps the path off the ego "
         "for headings within 20 deg of the optical axis",
         true},
        {"ego_speed_kmh", "0", "[0, 150]", "km/h", "the ego's speed, driving straight north (0: standing)"}}},
      {"lane_change",
       "the ego drives in its lane; a car in the adjacent lane changes into it ahead",
       {{"ego_speed_kmh", "40", "[0, 150]", "km/h", "the ego's speed"},
        {"speed_kmh", "50", "[5, 150]", "km/h", "the target's speed along its path"},
        {"gap_m", "15", "[2, 100]", "m", "range (z) of the target's centre halfway through its lane change"},
        {"offset_m", "-3.5", "[-10, 10]", "m", "the adjacent lane's centre from the ego lane's (-3.5: the left lane)"},
        {"change_s", "3", "[0.5, 10]", "s", "duration of the lane change (a half cosine in lateral position)"}}},
      {"highway",
       "motorway traffic: a car ahead in the ego's lane, one overtaking on the left, one oncoming beyond a median",
       {{"ego_speed_kmh", "100", "[0, 180]", "km/h", "the ego's speed, driving straight north in its lane"},
        {"ahead_speed_kmh", "100", "[0, 180]", "km/h", "speed of the car ahead in the ego's lane (vehicle ahead)"},
        {"gap_m", "30", "[1, 100]", "m", "range of the car ahead's rear bumper from the ego's front bumper at frame 0"},
        {"overtake_speed_kmh", "130", "[0, 180]", "km/h",
         "speed of the car in the next lane to the left, 3.5 m from the ego's (vehicle overtaker)"},
        {"overtake_start_m", "-5", "[-100, 100]", "m",
         "range (z) of the overtaker's centre at frame 0 (negative: behind the ego's front bumper)"},
        {"oncoming_speed_kmh", "100", "[0, 180]", "km/h", "speed of the car driving south beyond the median (vehicle oncoming)"},
        {"oncoming_offset_m", "-8", "[-20, 20]", "m",
         "the oncoming lane's centre from the ego lane's (-8: the overtaking lane, a 1 m median, half a lane)"},
        {"oncoming_enter_s", "3", "[0, 20]", "s", "when the oncoming car's centre enters the camera's view"}}},
  };
  return table;
}

}  // namespace

const std::vector<GeneratorSpec>& scenario_generators() { return generators(); }

const GeneratorSpec* find_generator(const std::string& name) {
  for (const auto& g : generators())
    if (g.name == name) return &g;
  return nullptr;
}

void set_family_parameter(const std::string& generator, std::map<std::string, std::string>& parameters,
                          const std::string& name, const std::string& value) {
  const GeneratorSpec* g = find_generator(generator);
  if (!g) throw std::invalid_argument("the scenario has no parameters (it names no sumo.generator)");
  const auto spec = std::find_if(g->parameters.begin(), g->parameters.end(),
                                 [&](const ParameterSpec& p) { return p.name == name; });
  if (spec == g->parameters.end()) {
    std::string names;
    for (const auto& p : g->parameters) names += (names.empty() ? "" : ", ") + p.name;
    throw std::invalid_argument("generator " + g->name + " has no parameter '" + name + "' (" + names + ")");
  }
  if (!(spec->allows_auto && value == "auto")) {
    std::string why;
    const std::optional<double> v = params::parse_value<double>(value, why);
    if (!v) throw std::invalid_argument(why + (spec->allows_auto ? " or auto" : ""));
    if (!params::Range(spec->range).contains(*v))
      throw std::invalid_argument(value + " is outside " + spec->range + " " + spec->unit);
  }
  parameters[name] = value;
}

void fill_family_defaults(const std::string& generator, std::map<std::string, std::string>& parameters) {
  if (const GeneratorSpec* g = find_generator(generator))
    for (const auto& p : g->parameters) parameters.emplace(p.name, p.default_value);
}

std::vector<params::ParameterInfo> family_parameter_infos() {
  std::vector<params::ParameterInfo> out;
  for (const GeneratorSpec& g : generators())
    for (const ParameterSpec& p : g.parameters)
      out.push_back({"param." + p.name, p.allows_auto ? "real or auto" : "real", p.default_value, p.range, p.unit,
                     g.name + ": " + p.doc});
  return out;
}

}  // namespace pgt::eval
