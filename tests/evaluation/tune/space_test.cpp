// The space file: the issue's example, the unit-cube mapping, and bad inputs, each one line naming
// the file, the key and its line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "evaluation/tune/space.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

fs::path write_space(const std::string& name, const std::string& text) {
  const fs::path dir = testing::scratch_dir("tune_space", name);
  fs::create_directories(dir);
  std::ofstream(dir / "space.yaml") << text;
  return dir / "space.yaml";
}

const char* const kExample = R"(parameters:
  tracker.velocity_diffusion_mps_per_sqrt_s: { min: 0.2, max: 4.0, scale: log }
  tracker.particles_per_cell: { min: 10, max: 100, type: int }
  tracker.model: { values: [journal, noise_aware] }
objective:                       # minimised; each term over the seeds' median
  - { metric: follow_leader/objects.leader.speed_mae_all_kmh, weight: 1 }
  - { metric: crossing_135/objects.crosser.orientation_motion_std_deg, weight: 0.3 }
constraints:                     # a trial that breaks one is infeasible
  - { metric: urban_mixed/grid.dynamic_fpr, max: 0.05 }
second_objective: timing_ms.tracking
)";

TEST(TuneSpace, ReadsTheIssuesExample) {
  const TuneSpace s = read_space_file(write_space("example", kExample));
  ASSERT_EQ(s.parameters.size(), 3u);
  EXPECT_EQ(s.parameters[0].key, "tracker.velocity_diffusion_mps_per_sqrt_s");
  EXPECT_EQ(s.parameters[0].kind, TuneParameter::Kind::real);
  EXPECT_TRUE(s.parameters[0].log_scale);
  EXPECT_EQ(s.parameters[0].line, 2);
  EXPECT_EQ(s.parameters[1].kind, TuneParameter::Kind::integer);
  EXPECT_EQ(s.parameters[2].kind, TuneParameter::Kind::choice);
  EXPECT_EQ(s.parameters[2].values, (std::vector<std::string>{"journal", "noise_aware"}));
  ASSERT_EQ(s.objective.size(), 2u);
  EXPECT_EQ(s.objective[0].metric.scenario, "follow_leader");
  EXPECT_EQ(s.objective[0].metric.key, "objects.leader.speed_mae_all_kmh");
  EXPECT_DOUBLE_EQ(s.objective[1].weight, 0.3);
  ASSERT_EQ(s.constraints.size(), 1u);
  EXPECT_EQ(*s.constraints[0].max, 0.05);
  EXPECT_FALSE(s.constraints[0].min);
  ASSERT_TRUE(s.two_objectives());
  EXPECT_EQ(s.second_objective->scenario, "");
  EXPECT_EQ(s.second_objective->key, "timing_ms.tracking");
}

TEST(TuneSpace, MapsTheUnitCubeToValues) {
  const TuneSpace s = read_space_file(write_space("mapping", kExample));
  const auto& diffusion = s.parameters[0];
  EXPECT_EQ(diffusion.value_at(0), "0.2");
  EXPECT_EQ(diffusion.value_at(1), "4");
  // Log scale: the middle of the cube is the geometric mean, sqrt(0.2 * 4).
  EXPECT_NEAR(std::stod(diffusion.value_at(0.5)), std::sqrt(0.8), 1e-5);
  EXPECT_EQ(diffusion.value_at(-3), "0.2");  // clamped
  const auto& particles = s.parameters[1];
  EXPECT_EQ(particles.value_at(0), "10");
  EXPECT_EQ(particles.value_at(0.5), "55");
  EXPECT_EQ(particles.value_at(0.51), "56");  // 55.9 rounds to the nearest
  EXPECT_EQ(particles.value_at(1), "100");
  const auto& model = s.parameters[2];
  EXPECT_EQ(model.value_at(0), "journal");
  EXPECT_EQ(model.value_at(0.49), "journal");
  EXPECT_EQ(model.value_at(0.5), "noise_aware");
  EXPECT_EQ(model.value_at(1), "noise_aware");
}

// Each bad file: the message is one line and starts with "FILE:LINE: KEY".
struct BadSpace {
  const char* name;
  std::string text;
  int line;
  std::string key_and_what;  // what follows "FILE:LINE: "
};

TEST(TuneSpace, BadFilesNameFileKeyAndLine) {
  const std::string objective = "objective:\n  - { metric: grid.velocity_rmse_mps }\n";
  const std::vector<BadSpace> cases = {
      {"unknown_top", "parameters:\n  tracker.seed: { min: 1, max: 2, type: int }\n" + objective + "budget: 3\n", 5,
       "budget: unknown key"},
      {"no_max", "parameters:\n  tracker.particles_per_cell: { min: 10, type: int }\n" + objective, 2,
       "tracker.particles_per_cell: needs min and max"},
      {"min_above_max", "parameters:\n  tracker.likelihood_floor: { min: 0.3, max: 0.1 }\n" + objective, 2,
       "tracker.likelihood_floor: min must be below max"},
      {"log_zero", "parameters:\n  tracker.likelihood_floor: { min: 0, max: 0.1, scale: log }\n" + objective, 2,
       "tracker.likelihood_floor.min: a log scale needs min > 0"},
      {"bad_scale", "parameters:\n  tracker.likelihood_floor: { min: 0.1, max: 0.2, scale: cubic }\n" + objective, 2,
       "tracker.likelihood_floor.scale: expected linear or log"},
      {"not_number", "parameters:\n\n  tracker.likelihood_floor: { min: low, max: 0.2 }\n" + objective, 3,
       "tracker.likelihood_floor.min: expected a number, got 'low'"},
      {"int_fraction", "parameters:\n  tracker.particles_per_cell: { min: 10.5, max: 20, type: int }\n" + objective, 2,
       "tracker.particles_per_cell: an int parameter needs whole min and max"},
      {"empty_values", "parameters:\n  tracker.model: { values: [] }\n" + objective, 2,
       "tracker.model.values: expected a non-empty list"},
      {"repeated_value", "parameters:\n  tracker.model:\n    values: [seed, seed]\n" + objective, 3,
       "tracker.model.values: 'seed' given twice"},
      {"unknown_field", "parameters:\n  tracker.likelihood_floor: { min: 0.1, max: 0.2, step: 1 }\n" + objective, 2,
       "tracker.likelihood_floor.step: unknown key"},
      {"repeated_key",
       "parameters:\n  tracker.likelihood_floor: { min: 0.1, max: 0.2 }\n  tracker.likelihood_floor: { min: 0.1, max: 0.3 }\n" + objective,
       3, "parameters.tracker.likelihood_floor: given twice (first on line 2)"},
      {"no_objective", "parameters:\n  tracker.likelihood_floor: { min: 0.1, max: 0.2 }\n", 1, "objective: missing"},
      {"unknown_metric",
       "parameters:\n  tracker.likelihood_floor: { min: 0.1, max: 0.2 }\nobjective:\n  - { metric: follow_leader/grid.nope }\n", 4,
       "objective.metric: unknown metric 'grid.nope'"},
      {"zero_weight",
       "parameters:\n  tracker.likelihood_floor: { min: 0.1, max: 0.2 }\nobjective:\n  - { metric: grid.dynamic_tpr, weight: 0 }\n", 4,
       "objective.weight: must not be 0"},
      {"constraint_without_bound",
       "parameters:\n  tracker.likelihood_floor: { min: 0.1, max: 0.2 }\n" + objective + "constraints:\n  - { metric: grid.dynamic_fpr }\n",
       6, "constraints: a constraint needs min: or max:"},
      {"yaml_syntax", "parameters:\n  tracker.likelihood_floor: { min: 0.1, max: 0.2\n" + objective, 3, ""},
  };
  for (const auto& c : cases) {
    const fs::path file = write_space(c.name, c.text);
    try {
      read_space_file(file);
      ADD_FAILURE() << c.name << ": no error";
    } catch (const ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.find('\n'), std::string::npos) << c.name << ": " << what;
      const std::string head = file.string() + ":" + std::to_string(c.line) + ": ";
      EXPECT_EQ(what.rfind(head + c.key_and_what, 0), 0u) << c.name << ": " << what;
    }
  }
}

// Against the scenarios: every key and value through the parameter table, on each scenario.
TEST(TuneSpace, ValidatesKeysAndValuesAgainstTheTable) {
  const std::vector<fs::path> scenarios = {kScenarios / "follow_leader", kScenarios / "crossing_135"};
  const std::string objective = "objective:\n  - { metric: follow_leader/grid.velocity_rmse_mps }\n";
  auto message = [&](const char* name, const std::string& text) -> std::string {
    const TuneSpace space = read_space_file(write_space(name, text));
    try {
      load_tuning_scenarios(space, scenarios, {}, 10);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  };
  const std::string good = "parameters:\n  tracker.velocity_diffusion_mps_per_sqrt_s: { min: 0.2, max: 4, scale: log }\n"
                           "  tracker.particles_per_cell: { min: 10, max: 100, type: int }\n"
                           "  tracker.model: { values: [seed, journal] }\n" + objective;
  {
    const TuneSpace space = read_space_file(write_space("good", good));
    EXPECT_EQ(load_tuning_scenarios(space, scenarios, {}, 10), (std::vector<std::string>{"follow_leader", "crossing_135"}));
  }
  const fs::path dir = fs::path(PGT_BINARY_DIR) / "test_tmp" / "tune_space";
  auto starts = [](const std::string& what, const std::string& head) {
    return what.rfind(head, 0) == 0 && what.find('\n') == std::string::npos;
  };
  std::string m = message("unknown_key", "parameters:\n  tracker.no_such_thing: { min: 1, max: 2 }\n" + objective);
  EXPECT_TRUE(starts(m, (dir / "unknown_key" / "space.yaml").string() + ":2: tracker.no_such_thing: ")) << m;
  m = message("out_of_range", "parameters:\n  tracker.likelihood_floor: { min: 0.1, max: 0.7 }\n" + objective);
  EXPECT_TRUE(starts(m, (dir / "out_of_range" / "space.yaml").string() + ":2: tracker.likelihood_floor: ")) << m;
  EXPECT_NE(m.find("0.7"), std::string::npos) << m;
  m = message("bad_choice", "parameters:\n  tracker.model: { values: [journal, kalman] }\n" + objective);
  EXPECT_TRUE(starts(m, (dir / "bad_choice" / "space.yaml").string() + ":2: tracker.model: ")) << m;
  EXPECT_NE(m.find("kalman"), std::string::npos) << m;
  m = message("int_as_real", "parameters:\n  tracker.particles_per_cell: { min: 10, max: 100 }\n" + objective);
  EXPECT_TRUE(starts(m, (dir / "int_as_real" / "space.yaml").string() + ":2: tracker.particles_per_cell: an integer parameter"))
      << m;
  m = message("bool_range", "parameters:\n  tracker.use_visibility: { min: 0, max: 1 }\n" + objective);
  EXPECT_TRUE(starts(m, (dir / "bool_range" / "space.yaml").string() + ":2: tracker.use_visibility: a bool parameter needs values"))
      << m;
  m = message("unknown_scenario", "parameters:\n  tracker.likelihood_floor: { min: 0.01, max: 0.2 }\n"
                                  "objective:\n  - { metric: grid.dynamic_tpr }\n  - { metric: urban_mixed/grid.dynamic_fpr }\n");
  EXPECT_TRUE(starts(m, (dir / "unknown_scenario" / "space.yaml").string() + ":5: objective.metric: 'urban_mixed/grid.dynamic_fpr'"))
      << m;
  EXPECT_NE(m.find("follow_leader, crossing_135"), std::string::npos) << m;
}

}  // namespace
}  // namespace pgt::eval
