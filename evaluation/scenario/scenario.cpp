#include "evaluation/scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <cerrno>
#include <cstring>
#include <set>

#include <sys/stat.h>
#include <unistd.h>

#include "evaluation/io/text_tools.h"
#include "evaluation/io/yaml_input.h"
#include "evaluation/scenario/input_limits.h"
#include "evaluation/scenario/parameters.h"
#include "evaluation/scenario/scenario_families.h"
#include "evaluation/scenario/work_limits.h"
#include "sim/sumo_outputs.h"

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
const Setting* Scenario::setting_of(const std::string& key) const {
  for (auto it = settings.rbegin(); it != settings.rend(); ++it)
    if (it->key == key) return &*it;
  return nullptr;
}

std::string Setting::error(const std::string& what) const {
  if (line > 0) return origin + ":" + std::to_string(line) + ": " + key + ": " + what;
  return origin + " " + key + ": " + what;
}

namespace {

using params::number;


// frames, at most WorkLimits::kMaxFrames (work_limits.h): beyond, the message gives the time and
// cache it would take. Checked where it is set and, for frames no setting gave (a SUMO
// configuration's end, a scenario family's own length), by the registry's check.
params::Parameter<Scenario> frames_parameter() {
  params::Parameter<Scenario> p = number("frames", &Scenario::frames, "(0, inf)", "frames",
                                         "frames simulated at dt (at most 100000: docs/limits.md)");
  p.set = [set = p.set](Scenario& s, std::string_view v) -> std::optional<std::string> {
    const int before = s.frames;
    if (auto error = set(s, v)) return error;
    if (auto beyond = frames_beyond_limit(s.frames)) {
      s.frames = before;
      return beyond;
    }
    return std::nullopt;
  };
  p.check = [check = p.check](const Scenario& s) -> std::optional<std::string> {
    if (auto error = check(s)) return error;
    return frames_beyond_limit(s.frames);
  };
  return p;
}

// The rules between tables (docs/limits.md; the tracker's own rows + cols rule is its validate()).
// The camera's pixels: checked as each camera.* key is set, so the setting that crosses the limit
// is the one named (num_disparities as set so far, for the estimate only).
std::optional<params::ParameterError> camera_pixels_rule(const Scenario& s) {
  if (auto beyond = pixels_beyond_limit(s.camera, s.stereo.num_disparities))
    return params::ParameterError{"camera.width", *beyond};
  return std::nullopt;
}

// Once every setting is in (make_stage_configs checks the run's configs, its seed and sensor
// derived): the road fit's RANSAC tests and the tracker's particles a frame (the key the message is
// about; a setting of another key it names is named instead where that key was not set), and
// SGBM's disparities against the image's width (OpenCV aborts otherwise), named by
// stereo.num_disparities where the user set it, else by camera.width; then the limits of
// input_limits.h (min_disparity_px + num_disparities, the occlusion bins, the panels).
std::optional<params::ParameterError> stage_rules(const Scenario& s) {
  if (auto error = work_beyond_limits(s.stereo, s.tracker)) return error;
  if (s.stereo.sensor == stereo::Sensor::kStereo && s.stereo.num_disparities >= s.camera.width) {
    const std::string disparities = std::to_string(s.stereo.num_disparities), width = std::to_string(s.camera.width);
    if (s.setting_of("stereo.num_disparities"))
      return params::ParameterError{"stereo.num_disparities", disparities + " must be below camera.width (" + width + ")"};
    return params::ParameterError{"camera.width", width + " must be above stereo.num_disparities (" + disparities + ")"};
  }
  return input_beyond_limits(s, s.camera, s.stereo, s.tracker);  // input_limits.h
}

// The scenario's own keys (camera.* is the stereo camera's table, the stages' keys their tables).
const params::ParameterTable<Scenario>& scenario_parameters() {
  using S = Scenario;
  using O = OdometrySpec;
  auto text = [](std::string S::*member) {
    return std::make_pair(
        [member](S& s, std::string_view v) -> std::optional<std::string> {
          s.*member = std::string(v);
          return std::nullopt;
        },
        [member](const S& s) { return s.*member; });
  };
  // The name goes into file and folder names (out/<name>, compare keys): a name safe_file_name
  // would change is refused, so no name leads out of --out.
  const auto name = std::make_pair(
      [](S& s, std::string_view v) -> std::optional<std::string> {
        const std::string wanted(v);
        const std::string safe = safe_file_name(wanted);
        if (safe != wanted)
          return "'" + wanted + "': a name goes into file names: letters, digits, '_', '-' and '.' only, not first '.', at most " +
                 std::to_string(kMaxFileNameBytes) + " bytes (e.g. '" + safe + "')";
        s.name = wanted;
        return std::nullopt;
      },
      [](const S& s) { return s.name; });
  const auto ego = text(&S::ego);
  static const params::ParameterTable<S> table({
      params::custom<S>("name", "text", "", "-", "the scenario's name in outputs; default: its folder's", name.first,
                        name.second),
      frames_parameter(),
      number("dt", &S::dt, "(0, inf)", "s", "frame period"),
      params::choice<S, std::string>("sensor", &S::sensor, {{"stereo", "stereo"}, {"ideal", "ideal"}},
                                     "stereo: SGBM on the rendered pair; ideal: the rendered depth (stereo.sensor)"),
      params::custom<S>(
          "sumo.config", "file", "", "-", "the scenario's .sumocfg, relative to its folder",
          [](S& s, std::string_view v) -> std::optional<std::string> {
            const std::filesystem::path path = s.dir / std::string(v);
            if (auto problem = file_problem(path)) return *problem + ": " + path.string();
            try {
              sim::check_sumo_outputs(path);
            } catch (const std::runtime_error& e) {
              return std::string(e.what());
            }
            s.sumocfg = path;
            return std::nullopt;
          },
          [](const S& s) { return s.sumocfg.string(); }),
      params::custom<S>(
          "sumo.generator", "name", "", "-", "instead of sumo.config: SUMO inputs written from `parameters:` (straight_path, lane_change)",
          [](S& s, std::string_view v) -> std::optional<std::string> {
            if (!find_generator(std::string(v))) return "no generator '" + std::string(v) + "' (straight_path, lane_change)";
            s.generator = std::string(v);
            return std::nullopt;
          },
          [](const S& s) { return s.generator; }),
      params::custom<S>("sumo.ego", "text", "", "-",
                        "the ego vehicle's SUMO id; empty: the first vehicle to depart; auto: the most moving actors in view",
                        ego.first, ego.second),
      number("sumo.ego_search_s", &S::ego_search_s, "[0, 3600]", "s",
             "sumo.ego auto with frames given: the vehicles departing within this time of the first one are "
             "candidates, each ranked over its own first frames"),
      number("sumo.seed", &S::sumo_seed, "[0, inf)", "-", "the run's seed (SUMO, odometry, stereo, tracker) unless --seed"),
      number("odometry.speed_noise_mps", &S::odometry, &O::speed_noise_mps, "[0, inf)", "m/s", "Gaussian std of the ego speed"),
      number("odometry.yaw_rate_noise_dps", &S::odometry, &O::yaw_rate_noise_dps, "[0, inf)", "deg/s",
             "Gaussian std of the ego yaw rate"),
      number("odometry.speed_bias_mps", &S::odometry, &O::speed_bias_mps, "(-inf, inf)", "m/s", "constant offset of the ego speed"),
      number("odometry.yaw_rate_bias_dps", &S::odometry, &O::yaw_rate_bias_dps, "(-inf, inf)", "deg/s",
             "constant offset of the ego yaw rate"),
      number("odometry.speed_scale_error_pct", &S::odometry, &O::speed_scale_error_pct, "[-50, 50]", "%",
             "scale error of the ego speed: it reads (1 + pct/100) times the truth (wheel radius, tyre wear)"),
      number("sim.range_of_interest_m", &S::range_of_interest_m, "(0, inf)", "m",
             "actors within this distance of the rig are simulated in detail and reported"),
      number("sim.lane_change_s", &S::lane_change_s, "[0, 60]", "s",
             "how long SUMO's lane changes take (--lanechange.duration) unless the .sumocfg sets it or "
             "lateral-resolution; 0: SUMO's default, a change within one step"),
  });
  return table;
}

// The line of a YAML node (1-based; 0 when yaml-cpp has none).
int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

// yaml-cpp keeps both entries of a key given twice in one mapping (and `node[key]` finds one of
// them): every mapping of the file is checked here, so a repeated key is an error naming its line.
void check_unique_keys(const YAML::Node& node, const std::filesystem::path& file, const std::string& prefix) {
  if (node.IsSequence()) {
    for (const auto& item : node) check_unique_keys(item, file, prefix);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> seen;
  for (const auto& entry : node) {
    const std::string key = prefix + (entry.first.IsScalar() ? entry.first.Scalar() : std::string("?"));
    const int line = line_of(entry.first);
    const auto [it, fresh] = seen.emplace(key, line);
    if (!fresh)
      throw ScenarioError(file.string() + ":" + std::to_string(line) + ": " + key + ": given twice (first on line " +
                          std::to_string(it->second) + ")");
    check_unique_keys(entry.second, file, key + ".");
  }
}

// Bounded (io/yaml_input.h: size, nesting, alias cycles and expansion) before any walk below.
YAML::Node load_yaml(const std::filesystem::path& file) {
  YAML::Node root;
  try {
    root = load_yaml_bounded(file);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(e.what());
  }
  check_unique_keys(root, file, "");
  return root;
}

// Reads one scenario.yaml; every message is prefixed "file:line: key: ".
class Reader {
 public:
  explicit Reader(std::filesystem::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    throw ScenarioError(file_.string() + ":" + std::to_string(line_of(node)) + ": " + key + ": " + what);
  }

  std::string scalar(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a scalar value");
    return node.Scalar();
  }

  double number(const YAML::Node& node, const std::string& key) const {
    std::string why;
    const auto value = params::parse_value<double>(scalar(node, key), why);
    if (!value) fail(node, key, why);
    return *value;
  }

  void require_map(const YAML::Node& node, const std::string& key) const {
    if (!node.IsMap()) fail(node, key, "expected a mapping");
  }
  void require_sequence(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence()) fail(node, key, "expected a list");
  }

  // One `key: value` of the file, on the key's line.
  void set(Scenario& s, const YAML::Node& key_node, const YAML::Node& value_node, const std::string& key) const {
    apply_override(s, Setting{key, scalar(value_node, key), file_.string(), line_of(key_node)});
  }

  Scenario read(const YAML::Node& root, const std::filesystem::path& dir) const {
    static const std::set<std::string> kBlocks = {"sumo",           "camera",     "odometry", "sim",       "tracker",
                                                  "stereo",         "reconstruction", "objects", "evaluation"};
    Scenario s;
    YAML::Node parameters;  // read once the generator is known, wherever the block stands
    s.dir = dir;
    s.name = safe_file_name(std::filesystem::weakly_canonical(std::filesystem::absolute(dir)).filename().string());
    if (!root.IsDefined() || root.IsNull()) throw ScenarioError(file_.string() + ":1: empty scenario file");
    require_map(root, "(top level)");
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>();
      const YAML::Node& value = entry.second;
      if (kBlocks.count(key)) {
        // A block's keys are its dotted keys: `tracker: { seed: 3 }` is tracker.seed.
        require_map(value, key);
        const std::string prefix = key + ".";
        for (const auto& sub : value) {
          const std::string sub_key = prefix + sub.first.as<std::string>();
          if (sub_key == "sumo.speed_profiles") read_speed_profiles(s, sub.second, sub_key);
          else set(s, sub.first, sub.second, sub_key);
        }
      } else if (key == "parameters") {
        require_map(value, key);
        parameters = value;
      } else if (key == "static_obstacles") {
        read_static_obstacles(s, value);
      } else if (key == "checks") {
        read_checks(s, value);
      } else if (key == "panel_frames") {
        require_sequence(value, key);
        for (const auto& f : value) {
          const double frame = number(f, key);
          if (frame != std::floor(frame) || frame < 0 || frame > 1e9) fail(f, key, "expected a frame index in [0, 1e9]");
          s.panel_frames.push_back(static_cast<int>(frame));
        }
      } else {
        set(s, entry.first, value, key);
      }
    }
    read_parameters(s, parameters);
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
  void read_parameters(Scenario& s, const YAML::Node& node) const {
    if (node.IsDefined() && !node.IsNull() && s.generator.empty())
      fail(node, "parameters", "needs sumo.generator (the generator that reads them)");
    for (const auto& p : node) {
      const std::string name = p.first.as<std::string>();
      try {
        set_scenario_parameter(s, name, scalar(p.second, "parameters." + name));
      } catch (const std::invalid_argument& e) {
        fail(p.first, "parameters." + name, e.what());
      }
    }
    if (!s.generator.empty()) fill_parameter_defaults(s);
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

namespace {

std::string errno_words(int error) {
  switch (error) {
    case ENOENT: return "no such file";
    case ELOOP: return "a loop of symbolic links";
    case ENOTDIR: return "a part of the path is not a folder";
    case EACCES: return "permission denied";
    case ENAMETOOLONG: return "the path is too long";
    default: return std::strerror(error);
  }
}

}  // namespace

std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    } else {
      out += c;
    }
  }
  return out;
}

std::optional<std::string> file_problem(const std::filesystem::path& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return errno_words(errno);
  if (S_ISDIR(st.st_mode)) return std::string("a folder, not a file");
  if (!S_ISREG(st.st_mode)) return std::string("not a regular file");
  if (::access(path.c_str(), R_OK) != 0) return errno_words(errno);
  return std::nullopt;
}

std::optional<std::string> folder_problem(const std::filesystem::path& path) {
  // The deepest part of the path that exists (or cannot be looked at) decides.
  for (std::filesystem::path p = path; !p.empty(); p = p.parent_path()) {
    struct stat st {};
    if (::stat(p.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) return (p == path ? std::string("not a folder") : p.string() + " is not a folder");
      return std::nullopt;
    }
    if (errno != ENOENT) return (p == path ? std::string() : p.string() + ": ") + errno_words(errno);
    if (p == p.parent_path()) break;
  }
  return std::nullopt;
}

Scenario load_scenario(const std::filesystem::path& dir_or_yaml) {
  std::error_code ec;
  // Anything that is not a .yaml/.yml file is taken as a scenario directory, so a mistyped
  // directory is reported as its missing scenario.yaml.
  const auto ext = dir_or_yaml.extension();
  const bool is_yaml = (ext == ".yaml" || ext == ".yml") && !std::filesystem::is_directory(dir_or_yaml, ec);
  const std::filesystem::path file = is_yaml ? dir_or_yaml : dir_or_yaml / "scenario.yaml";
  if (auto problem = file_problem(file)) throw ScenarioError(file.string() + ": " + *problem);
  const YAML::Node root = load_yaml(file);
  const std::filesystem::path dir = file.parent_path().empty() ? "." : file.parent_path();
  try {
    return Reader(file).read(root, dir);
  } catch (const YAML::Exception& e) {  // a node of the wrong kind (a map as a key, ...): where it is
    throw ScenarioError(file.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

void require_distinct_names(const std::vector<std::filesystem::path>& dirs, const std::vector<std::string>& names) {
  std::map<std::string, std::size_t> first;
  for (std::size_t i = 0; i < names.size() && i < dirs.size(); ++i) {
    const auto [it, fresh] = first.emplace(names[i], i);
    if (fresh) continue;
    const auto& a = dirs[it->second];
    const auto& b = dirs[i];
    std::error_code ec;
    if (a == b || std::filesystem::equivalent(a, b, ec))
      throw ScenarioError("scenario " + b.string() + " given twice");
    throw ScenarioError("scenarios " + a.string() + " and " + b.string() + " have one name '" + names[i] +
                        "' (scenario.yaml's name:, else the folder's): their results could not be told apart; give each its own name");
  }
}

Scenario scenario_from_sumocfg(const std::filesystem::path& cfg, const std::string& ego) {
  if (auto problem = file_problem(cfg)) throw ScenarioError(cfg.string() + ": " + *problem);
  try {
    sim::check_sumo_outputs(cfg);
  } catch (const std::runtime_error& e) {
    throw ScenarioError(e.what());
  }
  Scenario s;
  s.name = safe_file_name(cfg.stem().string());
  s.dir = cfg.parent_path().empty() ? "." : cfg.parent_path();
  s.sumocfg = cfg;
  s.ego = ego.empty() ? "auto" : ego;
  s.bare_sumocfg = true;
  return s;
}

void set_scenario_parameter(Scenario& s, const std::string& name, const std::string& value) {
  set_family_parameter(s.generator, s.parameters, name, value);
}

void fill_parameter_defaults(Scenario& s) { fill_family_defaults(s.generator, s.parameters); }

namespace {

// param.*: set through the scenario's family, listed with the scenario's values (resolved once
// the world is generated), described family by family.
params::Registry<Scenario>::Entry family_parameters() {
  constexpr std::size_t kPrefix = 6;  // "param."
  params::Registry<Scenario>::Entry e;
  e.prefix = "param.";
  e.declares = [](std::string_view key) { return key.size() > kPrefix; };
  e.set = [](Scenario& s, std::string_view key, std::string_view value) -> std::optional<std::string> {
    try {
      set_scenario_parameter(s, std::string(key.substr(kPrefix)), std::string(value));
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::nullopt;
  };
  e.values = [](const Scenario& s) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& [name, value] : s.parameters) out.emplace_back("param." + name, value);
    return out;
  };
  e.describe = family_parameter_infos;
  return e;
}

}  // namespace

const params::Registry<Scenario>& scenario_registry() {
  using R = params::Registry<Scenario>;
  using S = Scenario;
  // Registration order is the order of `pgt params`, of the checks and of a run's settings list
  // (the scenario's own keys are listed by make_stage_configs itself: name, seed, frames, dt, sensor).
  static const R registry({
      R::own("", scenario_parameters()),
      R::table("camera.", stereo::camera_parameters(), &S::camera, true, &stereo::validate),
      R::table("camera.", camera_fault_parameters(), &S::faults),
      R::table("tracker.", grid::tracker_parameters(), &S::tracker, true, &grid::validate),
      R::table("stereo.", stereo::stereo_parameters(), &S::stereo, true, &stereo::validate),
      R::table("reconstruction.", recon::reconstruction_parameters(), &S::reconstruction, true, &recon::validate),
      R::table("objects.", objects::object_parameters(), &S::objects, true, &objects::validate),
      R::table("evaluation.", evaluation_parameters(), &S::evaluation, true, &validate),
      family_parameters(),  // param.*, the scenario families' (scenario_families.h)
      R::rule(camera_pixels_rule, {"camera."}),
      R::rule(stage_rules),
  });
  return registry;
}

void apply_override(Scenario& scenario, const Setting& setting) {
  if (auto error = scenario_registry().set(scenario, setting.key, setting.value))
    throw ScenarioError(setting.error(error->message));
  scenario.settings.push_back(setting);
  if (setting.key == "frames") scenario.frames_set = true;
}

std::vector<Setting> read_params_file(const std::filesystem::path& file) {
  if (auto problem = file_problem(file)) throw ScenarioError(file.string() + ": " + *problem);
  const YAML::Node root = load_yaml(file);
  std::vector<Setting> out;
  if (!root.IsDefined() || root.IsNull()) return out;  // an empty file overrides nothing
  if (!root.IsMap()) throw ScenarioError(file.string() + ":" + std::to_string(line_of(root)) + ": expected key: value lines");
  // Blocks flatten to dotted keys, so a file may read like scenario.yaml or like `--set` lines.
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& map, const std::string& prefix) {
    for (const auto& entry : map) {
      const std::string key = prefix + entry.first.as<std::string>();
      const int line = line_of(entry.first);
      if (entry.second.IsMap()) {
        walk(entry.second, key + ".");
      } else if (entry.second.IsScalar()) {
        out.push_back({key, entry.second.Scalar(), file.string(), line});
      } else {
        throw ScenarioError(file.string() + ":" + std::to_string(line) + ": " + key + ": expected a scalar value");
      }
    }
  };
  try {
    walk(root, "");
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  // Keys given twice through different spellings (a block and a dotted key) are refused as well.
  std::map<std::string, int> seen;
  for (const auto& s : out) {
    const auto [it, fresh] = seen.emplace(s.key, s.line);
    if (!fresh) throw ScenarioError(s.error("given twice (first on line " + std::to_string(it->second) + ")"));
  }
  return out;
}

std::vector<params::ParameterInfo> settable_parameters() { return scenario_registry().describe(); }

sim::SimulationConfig simulation_config(const Scenario& s) {
  constexpr double kDegToRad = M_PI / 180.0;
  sim::SimulationConfig c;
  c.sumocfg = s.sumocfg;
  c.ego_id = s.ego;
  c.seed = static_cast<std::uint64_t>(s.sumo_seed);
  c.dt_s = s.dt;
  c.baseline_m = s.camera.baseline_m;
  c.range_of_interest_m = s.range_of_interest_m;
  c.lane_change_s = s.lane_change_s;
  c.odometry.speed_noise_mps = s.odometry.speed_noise_mps;
  c.odometry.speed_bias_mps = s.odometry.speed_bias_mps;
  c.odometry.yaw_rate_noise_rps = s.odometry.yaw_rate_noise_dps * kDegToRad;
  c.odometry.yaw_rate_bias_rps = s.odometry.yaw_rate_bias_dps * kDegToRad;
  c.odometry.speed_scale_error = s.odometry.speed_scale_error_pct / 100.0;
  for (const auto& o : s.static_obstacles) {
    c.static_obstacles.push_back({o.id, o.type, o.x, o.y, o.heading_deg * kDegToRad, o.length_m, o.width_m, o.height_m});
  }
  for (const auto& [id, knots] : s.speed_profiles) c.speed_profiles[id].knots = knots;
  return c;
}

}  // namespace pgt::eval
