#pragma once
// The scenario families' parameters (param.*), declared once per family: each parameter's name,
// default, range, unit and one line of doc, and a value checked against them with the parser and
// ranges every key goes through (params/parameter_table.h). Below scenario.h: a family is its name
// and a map of parameter values here, so the scenario file (scenario.cpp) uses this and the
// generator that lays the worlds out (scenario_generator.h) uses both, never the other way round.
// May use params/ and the standard library.
#include <map>
#include <string>
#include <vector>

#include "params/parameter_table.h"

namespace pgt::eval {

// One parameter of a family: its name (the key is param.NAME), default, range (an interval as
// params::Range writes it), unit and doc.
struct ParameterSpec {
  std::string name;
  std::string default_value;
  std::string range;         // "[0, 360]"
  std::string unit, doc;
  bool allows_auto = false;  // the value "auto" lets the generator choose (said in doc)
};

struct GeneratorSpec {
  std::string name, doc;
  std::vector<ParameterSpec> parameters;
};

const std::vector<GeneratorSpec>& scenario_generators();
const GeneratorSpec* find_generator(const std::string& name);  // nullptr: no such generator

// parameters[name] = value, after checking the name against the family `generator` and the value
// against its range. Throws std::invalid_argument saying what is wrong (the caller adds the file
// and key); an empty or unknown `generator`: the scenario has no parameters.
void set_family_parameter(const std::string& generator, std::map<std::string, std::string>& parameters,
                          const std::string& name, const std::string& value);
// Every parameter of the family not in `parameters` yet gets its default.
void fill_family_defaults(const std::string& generator, std::map<std::string, std::string>& parameters);

// Every family's parameters as `pgt params` lists them: key param.NAME, type real (or real or
// auto), default, range, unit, doc "FAMILY: doc" (a key two families share, once for each).
std::vector<params::ParameterInfo> family_parameter_infos();

}  // namespace pgt::eval
