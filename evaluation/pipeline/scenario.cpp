#include "evaluation/pipeline/scenario.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <set>

#include "evaluation/pipeline/scenario_generator.h"

namespace pgt::eval {

const char* to_string(CheckOver over) {
  switch (over) {
    case CheckOver::kMean: return "mean";
    case CheckOver::kWorst: return "worst";
    case CheckOver::kEvery: return "every";
    case CheckOver::kMedian: break;
  }
  return "median";
}
namespace {

const std::set<std::string> kRawBlocks = {"tracker", "stereo", "reconstruction", "evaluation"};

// Strict conversions: the whole text must be the number.
double parse_double(const std::string& text) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument("expected a number, got '" + text + "'");
  }
  if (used != text.size() || !std::isfinite(value)) throw std::invalid_argument("expected a number, got '" + text + "'");
  return value;
}

int parse_int(const std::string& text) {
  size_t used = 0;
  long value = 0;
  try {
    value = std::stol(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument("expected an integer, got '" + text + "'");
  }
  if (used != text.size() || value < INT32_MIN || value > INT32_MAX)
    throw std::invalid_argument("expected an integer, got '" + text + "'");
  return static_cast<int>(value);
}

double positive(double v) {
  if (!(v > 0)) throw std::invalid_argument("must be > 0");
  return v;
}
double non_negative(double v) {
  if (!(v >= 0)) throw std::invalid_argument("must be >= 0");
  return v;
}
int positive_int(int v) {
  if (v <= 0) throw std::invalid_argument("must be > 0");
  return v;
}

using Setter = std::function<void(Scenario&, const std::string&)>;

// Every scalar key outside the raw blocks, shared by the YAML reader and --set, so both
// validate the same way.
const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"name", [](Scenario& s, const std::string& v) { s.name = v; }},
      {"frames",
       [](Scenario& s, const std::string& v) {
         s.frames = positive_int(parse_int(v));
         s.frames_set = true;
       }},
      {"dt", [](Scenario& s, const std::string& v) { s.dt = positive(parse_double(v)); }},
      {"sensor",
       [](Scenario& s, const std::string& v) {
         if (v != "stereo" && v != "ideal") throw std::invalid_argument("expected stereo or ideal, got '" + v + "'");
         s.sensor = v;
       }},
      {"sumo.config",
       [](Scenario& s, const std::string& v) {
         const std::filesystem::path path = s.dir / v;
         std::error_code ec;
         if (!std::filesystem::is_regular_file(path, ec)) throw std::invalid_argument("no such file: " + path.string());
         s.sumocfg = path;
       }},
      {"sumo.generator",
       [](Scenario& s, const std::string& v) {
         if (!find_generator(v)) throw std::invalid_argument("no generator '" + v + "' (straight_path, lane_change)");
         s.generator = v;
       }},
      {"sumo.ego", [](Scenario& s, const std::string& v) { s.ego = v; }},
      {"sumo.seed",
       [](Scenario& s, const std::string& v) { s.sumo_seed = static_cast<int>(non_negative(parse_int(v))); }},
      {"camera.width", [](Scenario& s, const std::string& v) { s.camera.width = positive_int(parse_int(v)); }},
      {"camera.height", [](Scenario& s, const std::string& v) { s.camera.height = positive_int(parse_int(v)); }},
      {"camera.focal_px", [](Scenario& s, const std::string& v) { s.camera.focal_px = positive(parse_double(v)); }},
      {"camera.baseline_m", [](Scenario& s, const std::string& v) { s.camera.baseline_m = positive(parse_double(v)); }},
      {"camera.height_m", [](Scenario& s, const std::string& v) { s.camera.height_m = positive(parse_double(v)); }},
      {"camera.pitch_deg",
       [](Scenario& s, const std::string& v) {
         const double pitch = parse_double(v);
         if (!(std::abs(pitch) < 90)) throw std::invalid_argument("must be within (-90, 90)");
         s.camera.pitch_deg = pitch;
       }},
      {"camera.cx", [](Scenario& s, const std::string& v) { s.camera.cx = parse_double(v); }},
      {"camera.cy", [](Scenario& s, const std::string& v) { s.camera.cy = parse_double(v); }},
      {"camera.max_range_m", [](Scenario& s, const std::string& v) { s.camera.max_range_m = positive(parse_double(v)); }},
      {"odometry.speed_noise_mps",
       [](Scenario& s, const std::string& v) { s.odometry.speed_noise_mps = non_negative(parse_double(v)); }},
      {"odometry.yaw_rate_noise_dps",
       [](Scenario& s, const std::string& v) { s.odometry.yaw_rate_noise_dps = non_negative(parse_double(v)); }},
      {"odometry.speed_bias_mps", [](Scenario& s, const std::string& v) { s.odometry.speed_bias_mps = parse_double(v); }},
      {"odometry.yaw_rate_bias_dps",
       [](Scenario& s, const std::string& v) { s.odometry.yaw_rate_bias_dps = parse_double(v); }},
      {"sim.range_of_interest_m",
       [](Scenario& s, const std::string& v) { s.range_of_interest_m = positive(parse_double(v)); }},
  };
  return table;
}

// Reads one scenario.yaml; every message is prefixed "file:line: key: ".
class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw ScenarioError(file_.string() + ":" + std::to_string(line) + ": " + key + ": " + what);
  }

  std::string scalar(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a scalar value");
    return node.Scalar();
  }

  double number(const YAML::Node& node, const std::string& key) const {
    try {
      return parse_double(scalar(node, key));
    } catch (const std::invalid_argument& e) {
      fail(node, key, e.what());
    }
  }

  void require_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, "expected a mapping");
  }
  void require_sequence(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence()) fail(node, key, "expected a list");
  }

  // key_node for an unknown key's line, value_node for a bad value's line.
  void set(Scenario& s, const YAML::Node& key_node, const YAML::Node& value_node, const std::string& key) const {
    const auto& table = setters();
    const auto it = table.find(key);
    if (it == table.end()) fail(key_node, key, "unknown key");
    try {
      it->second(s, scalar(value_node, key));
    } catch (const std::invalid_argument& e) {
      fail(value_node, key, e.what());
    }
  }

  Scenario read(const YAML::Node& root, const std::filesystem::path& dir) const {
    Scenario s;
    YAML::Node parameters;
    s.dir = dir;
    s.name = std::filesystem::weakly_canonical(std::filesystem::absolute(dir)).filename().string();
    if (!root.IsDefined() || root.IsNull()) throw ScenarioError(file_.string() + ":1: empty scenario file");
    require_map(root, "(top level)");
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>();
      const YAML::Node& value = entry.second;
      if (key == "sumo" || key == "camera" || key == "odometry" || key == "sim") {
        require_map(value, key);
        for (const auto& sub : value) {
          const std::string sub_key = key + "." + sub.first.as<std::string>();
          if (sub_key == "sumo.speed_profiles") read_speed_profiles(s, sub.second, sub_key);
          else set(s, sub.first, sub.second, sub_key);
        }
      } else if (kRawBlocks.count(key)) {
        require_map(value, key);
        for (const auto& sub : value) {
          const std::string sub_key = key + "." + sub.first.as<std::string>();
          s.params[sub_key] = scalar(sub.second, sub_key);
        }
      } else if (key == "static_obstacles") {
        read_static_obstacles(s, value);
      } else if (key == "parameters") {
        require_map(value, key);
        parameters = value;
      } else if (key == "checks") {
        read_checks(s, value);
      } else if (key == "panel_frames") {
        require_sequence(value, key);
        for (const auto& f : value) {
          const double frame = number(f, key);
          if (frame != std::floor(frame) || frame < 0) fail(f, key, "expected a frame index >= 0");
          s.panel_frames.push_back(static_cast<int>(frame));
        }
      } else {
        set(s, entry.first, value, key);
      }
    }
    read_parameters(s, root, parameters);
    if (s.sumocfg.empty() && s.generator.empty())
      fail(root, "sumo.config", "missing (the scenario's .sumocfg file, or sumo.generator)");
    if (!s.sumocfg.empty() && !s.generator.empty()) fail(root["sumo"], "sumo", "give config or generator, not both");
    for (const int f : s.panel_frames) {
      if (f >= s.frames) fail(root["panel_frames"], "panel_frames", "frame " + std::to_string(f) + " >= frames");
    }
    return s;
  }

 private:
  // parameters: { NAME: default, ... } of the scenario's generator (scenario_generator.h).
  void read_parameters(Scenario& s, const YAML::Node& root, const YAML::Node& node) const {
    if (node.IsDefined() && !node.IsNull() && s.generator.empty())
      fail(root["parameters"], "parameters", "needs sumo.generator (the generator that reads them)");
    for (const auto& p : node) {
      const std::string name = p.first.as<std::string>();
      try {
        set_scenario_parameter(s, name, scalar(p.second, "parameters." + name));
      } catch (const std::invalid_argument& e) {
        fail(p.first, "parameters." + name, e.what());
      }
    }
    fill_parameter_defaults(s);
  }

  void read_speed_profiles(Scenario& s, const YAML::Node& node, const std::string& key) const {
    require_map(node, key);
    for (const auto& profile : node) {
      const std::string id = profile.first.as<std::string>();
      const std::string profile_key = key + "." + id;
      require_sequence(profile.second, profile_key);
      std::vector<std::pair<double, double>> knots;
      for (const auto& knot : profile.second) {
        if (!knot.IsSequence() || knot.size() != 2) fail(knot, profile_key, "expected [time_s, speed_mps]");
        const double t = number(knot[0], profile_key), v = number(knot[1], profile_key);
        if (v < 0) fail(knot, profile_key, "speed must be >= 0");
        if (!knots.empty() && !(t > knots.back().first)) fail(knot, profile_key, "times must increase");
        knots.emplace_back(t, v);
      }
      if (knots.empty()) fail(profile.second, profile_key, "no points");
      s.speed_profiles[id] = std::move(knots);
    }
  }

  void read_static_obstacles(Scenario& s, const YAML::Node& node) const {
    const std::string key = "static_obstacles";
    require_sequence(node, key);
    std::set<std::string> ids;
    for (const auto& item : node) {
      require_map(item, key);
      StaticObstacleSpec o;
      std::set<std::string> given;
      for (const auto& field : item) {
        const std::string name = field.first.as<std::string>();
        const std::string field_key = key + "." + name;
        given.insert(name);
        if (name == "id") o.id = scalar(field.second, field_key);
        else if (name == "type") o.type = scalar(field.second, field_key);
        else if (name == "x") o.x = number(field.second, field_key);
        else if (name == "y") o.y = number(field.second, field_key);
        else if (name == "heading_deg") o.heading_deg = number(field.second, field_key);
        else if (name == "length_m") o.length_m = number(field.second, field_key);
        else if (name == "width_m") o.width_m = number(field.second, field_key);
        else if (name == "height_m") o.height_m = number(field.second, field_key);
        else fail(field.first, field_key, "unknown key");
      }
      for (const char* required : {"id", "type", "x", "y"}) {
        if (!given.count(required)) fail(item, key + "." + required, "missing");
      }
      // Defaults by type: a pole, a road sign's post and plate, a generic box (m).
      static const std::map<std::string, std::array<double, 3>> kSizes = {
          {"pole", {0.15, 0.15, 3.0}}, {"sign", {0.1, 0.7, 2.2}}, {"box", {1.0, 1.0, 1.0}}};
      const auto size = kSizes.find(o.type);
      if (size == kSizes.end()) fail(item["type"], key + ".type", "expected pole, sign or box, got '" + o.type + "'");
      if (!given.count("length_m")) o.length_m = size->second[0];
      if (!given.count("width_m")) o.width_m = size->second[1];
      if (!given.count("height_m")) o.height_m = size->second[2];
      if (!(o.length_m > 0 && o.width_m > 0 && o.height_m > 0)) fail(item, key, "sizes must be > 0");
      if (!ids.insert(o.id).second) fail(item["id"], key + ".id", "duplicate id '" + o.id + "'");
      s.static_obstacles.push_back(o);
    }
  }

  CheckOver over(const YAML::Node& node) const {
    const std::string text = scalar(node, "checks.over");
    for (const CheckOver o : {CheckOver::kMedian, CheckOver::kMean, CheckOver::kWorst, CheckOver::kEvery})
      if (text == to_string(o)) return o;
    fail(node, "checks.over", "'" + text + "' is not one of median, mean, worst, every");
  }

  void read_checks(Scenario& s, const YAML::Node& node) const {
    const std::string key = "checks";
    require_sequence(node, key);
    for (const auto& item : node) {
      require_map(item, key);
      CheckSpec c;
      c.line = item.Mark().line + 1;
      for (const auto& field : item) {
        const std::string name = field.first.as<std::string>();
        if (name == "metric") c.metric = scalar(field.second, "checks.metric");
        else if (name == "min") c.min = number(field.second, "checks.min");
        else if (name == "max") c.max = number(field.second, "checks.max");
        else if (name == "over") c.over = over(field.second);
        else if (name == "expect_fail") {
          c.expect_fail = scalar(field.second, "checks.expect_fail");
          if (c.expect_fail->empty()) fail(field.second, "checks.expect_fail", "give the reason in a sentence");
        } else fail(field.first, "checks." + name, "unknown key");
      }
      if (c.metric.empty()) fail(item, "checks.metric", "missing");
      if (!c.min && !c.max) fail(item, "checks", "'" + c.metric + "' needs min or max");
      if (c.min && c.max && *c.min > *c.max) fail(item, "checks", "'" + c.metric + "': min > max");
      s.checks.push_back(c);
    }
  }

  std::filesystem::path file_;
};

}  // namespace

Scenario load_scenario(const std::filesystem::path& dir_or_yaml) {
  std::error_code ec;
  // Anything that is not a .yaml/.yml file is taken as a scenario directory, so a mistyped
  // directory is reported as its missing scenario.yaml.
  const auto ext = dir_or_yaml.extension();
  const bool is_yaml = (ext == ".yaml" || ext == ".yml") && !std::filesystem::is_directory(dir_or_yaml, ec);
  const std::filesystem::path file = is_yaml ? dir_or_yaml : dir_or_yaml / "scenario.yaml";
  if (!std::filesystem::is_regular_file(file, ec)) throw ScenarioError(file.string() + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();
  return Reader(file).read(root, dir);
}

Scenario scenario_from_sumocfg(const std::filesystem::path& cfg, const std::string& ego) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(cfg, ec)) throw ScenarioError(cfg.string() + ": no such file");
  Scenario s;
  s.name = cfg.stem().string();
  s.dir = cfg.parent_path().empty() ? "." : cfg.parent_path();
  s.sumocfg = cfg;
  s.ego = ego;
  return s;
}

void apply_override(Scenario& scenario, const std::string& dotted_key, const std::string& value) {
  const auto dot = dotted_key.find('.');
  if (dot != std::string::npos && kRawBlocks.count(dotted_key.substr(0, dot)) && dot + 1 < dotted_key.size()) {
    scenario.params[dotted_key] = value;
    return;
  }
  if (dotted_key.rfind("param.", 0) == 0) {
    try {
      set_scenario_parameter(scenario, dotted_key.substr(6), value);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError("--set " + dotted_key + ": " + (scenario.dir / "scenario.yaml").string() + ": " + e.what());
    }
    return;
  }
  const auto& table = setters();
  const auto it = table.find(dotted_key);
  if (it == table.end()) throw ScenarioError("--set " + dotted_key + ": unknown key");
  try {
    it->second(scenario, value);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError("--set " + dotted_key + ": " + e.what());
  }
}

sim::SimulationConfig simulation_config(const Scenario& s) {
  constexpr double kDegToRad = M_PI / 180.0;
  sim::SimulationConfig c;
  c.sumocfg = s.sumocfg;
  c.ego_id = s.ego;
  c.seed = static_cast<std::uint64_t>(s.sumo_seed);
  c.dt_s = s.dt;
  c.baseline_m = s.camera.baseline_m;
  c.range_of_interest_m = s.range_of_interest_m;
  c.odometry.speed_noise_mps = s.odometry.speed_noise_mps;
  c.odometry.speed_bias_mps = s.odometry.speed_bias_mps;
  c.odometry.yaw_rate_noise_rps = s.odometry.yaw_rate_noise_dps * kDegToRad;
  c.odometry.yaw_rate_bias_rps = s.odometry.yaw_rate_bias_dps * kDegToRad;
  for (const auto& o : s.static_obstacles) {
    c.static_obstacles.push_back({o.id, o.type, o.x, o.y, o.heading_deg * kDegToRad, o.length_m, o.width_m, o.height_m});
  }
  for (const auto& [id, knots] : s.speed_profiles) c.speed_profiles[id].knots = knots;
  return c;
}

}  // namespace pgt::eval
