#include "sim/simulation.h"

// The only translation unit (with its helpers below) that talks to libsumo.
#include <libsumo/libsumo.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <fcntl.h>
#include <unistd.h>

#include "sim/geometry.h"
#include "sim/scenery.h"
#include "sim/sumo_outputs.h"
#include "sim/sumo_staging.h"

namespace pgt::sim {
namespace {

// libsumo is a process-wide singleton; this flag makes a second live Simulation an error
// instead of silently sharing (and corrupting) the first one's SUMO state.
std::atomic<bool> g_simulation_active{false};
std::atomic<int> g_run_counter{0};

// Options that make SUMO print and stop instead of simulating.
const std::set<std::string> kForbiddenOptions = {"-?", "--help", "-V", "--version", "-C", "--save-configuration",
                                                 "--save-template", "--save-schema", "--print-options"};

// Simulated time in messages: at most three decimals, no trailing zeros (12.35, 3600).
std::string seconds_text(double t) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3f", t);
  std::string out = text;
  while (out.size() > 1 && out.back() == '0') out.pop_back();
  if (!out.empty() && out.back() == '.') out.pop_back();
  return out;
}

std::string read_file_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  // One line: SUMO's log has one "Error: ..." line per message.
  std::replace(s.begin(), s.end(), '\n', ' ');
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::vector<Eigen::Vector2d> to_points(const libsumo::TraCIPositionVector& shape) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(shape.value.size());
  for (const auto& p : shape.value) points.emplace_back(p.x, p.y);
  return points;
}

// SUMO restores nothing of std::cout's state (it leaves fixed, 2 decimals after load).
class StreamStateGuard {
 public:
  StreamStateGuard() : flags_(std::cout.flags()), precision_(std::cout.precision()) {}
  ~StreamStateGuard() {
    std::cout.flags(flags_);
    std::cout.precision(precision_);
  }
 private:
  std::ios::fmtflags flags_;
  std::streamsize precision_;
};

// SUMO prints its load errors ("Error: File 'x' is not accessible") on stderr and keeps only
// "Process Error" in the exception; its --error-log file is not flushed until the next load.
// While loading, stderr goes to a file whose text then becomes part of our error message,
// so library code prints nothing and the message says what SUMO said.
class StderrCapture {
 public:
  explicit StderrCapture(std::filesystem::path file) : file_(std::move(file)) {
    std::cerr.flush();
    std::fflush(stderr);
    const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0) return;
    saved_ = ::dup(STDERR_FILENO);
    if (saved_ >= 0) ::dup2(fd, STDERR_FILENO);
    ::close(fd);
  }
  ~StderrCapture() { restore(); }
  // Restores stderr and returns what was written meanwhile, on one line.
  std::string restore() {
    if (saved_ < 0) return {};
    std::cerr.flush();
    std::fflush(stderr);
    ::dup2(saved_, STDERR_FILENO);
    ::close(saved_);
    saved_ = -1;
    std::string text = read_file_text(file_);
    std::error_code ec;
    std::filesystem::remove(file_, ec);
    return text;
  }
 private:
  std::filesystem::path file_;
  int saved_ = -1;
};

// SUMO's --seed is a 32-bit int: seeds up to 2^31 - 1 go to SUMO as they are, larger ones are
// folded into that range (the odometry generator and the tracker keep all 64 bits).
std::uint64_t sumo_seed(std::uint64_t seed) {
  constexpr std::uint64_t kMax = 2147483647u;
  return seed <= kMax ? seed : (seed ^ (seed >> 31)) % kMax;
}

// A private folder per SUMO load, removed with everything in it when the load ends: SUMO's error
// log and what an output that writes many files would write (sim/sumo_outputs.h).
class ScratchDir {
 public:
  ScratchDir()
      : path_(std::filesystem::temp_directory_path() /
              ("pgt_sumo_" + std::to_string(::getpid()) + "_" + std::to_string(g_run_counter++))) {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
    std::filesystem::create_directory(path_, ec);
    if (ec) throw SimulationError(path_.string() + ": cannot create SUMO's scratch folder: " + ec.message());
    std::filesystem::permissions(path_, std::filesystem::perms::owner_all, ec);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path error_log() const { return path_ / "error.log"; }
 private:
  std::filesystem::path path_;
};

// Loads SUMO for config with SUMO's error log and any file an output option would write in
// scratch; throws SimulationError with what SUMO said. Every option of the configuration and of
// config.extra_sumo_options that writes a file is overridden first (sim/sumo_outputs.h), and every
// input file that names an output is read from a staged copy that writes nowhere (sim/sumo_staging.h).
// Lane changes take config.lane_change_s unless the configuration says how they go.
void load_sumo(const SimulationConfig& config, const ScratchDir& scratch) {
  const std::filesystem::path error_log = scratch.error_log();
  std::vector<std::string> silenced;  // then the bench's own defaults for SUMO
  try {
    // Outputs named inside the input files first (staged copies in scratch), then the options.
    const std::vector<std::string> staged =
        staged_sumo_inputs(config.sumocfg, config.extra_sumo_options, scratch.path() / "inputs");
    silenced = silenced_sumo_options(config.sumocfg, staged, scratch.path());
    if (config.lane_change_s > 0 &&
        !sumo_option_set(config.sumocfg, config.extra_sumo_options, {"lanechange.duration", "lateral-resolution"}))
      silenced.insert(silenced.end(), {"--lanechange.duration", std::to_string(config.lane_change_s)});
  } catch (const std::runtime_error& e) {
    throw SimulationError(e.what());
  }
  std::vector<std::string> args = {"-c", config.sumocfg.string(),
                                   "--step-length", std::to_string(config.dt_s),
                                   "--seed", std::to_string(sumo_seed(config.seed)),
                                   "--error-log", error_log.string(),
                                   "--no-step-log", "true", "--no-warnings", "true",
                                   "--duration-log.disable", "true"};
  args.insert(args.end(), silenced.begin(), silenced.end());
  std::string load_error;
  {
    StderrCapture capture(error_log.string() + ".stderr");
    try {
      StreamStateGuard guard;
      libsumo::Simulation::load(args);
    } catch (const std::exception& e) {
      load_error = e.what();
    }
    const std::string printed = capture.restore();
    if (!load_error.empty() && !printed.empty()) load_error += " (" + printed + ")";
  }
  if (!load_error.empty()) throw SimulationError(config.sumocfg.string() + ": SUMO failed to load: " + load_error);
}

}  // namespace

double SpeedProfile::at(double time_s) const {
  if (knots.empty()) return 0;
  if (time_s <= knots.front().first) return knots.front().second;
  for (size_t i = 1; i < knots.size(); ++i) {
    if (time_s <= knots[i].first) {
      const auto& [t0, v0] = knots[i - 1];
      const auto& [t1, v1] = knots[i];
      return v0 + (v1 - v0) * (time_s - t0) / (t1 - t0);
    }
  }
  return knots.back().second;
}

std::optional<params::ParameterError> validate(const SimulationConfig& c) {
  using params::ParameterError;
  if (c.sumocfg.empty()) return ParameterError{"SimulationConfig.sumocfg", "no SUMO configuration given"};
  std::error_code ec;
  if (!std::filesystem::is_regular_file(c.sumocfg, ec))
    return ParameterError{"SimulationConfig.sumocfg", "SUMO configuration not found: " + c.sumocfg.string()};
  if (!(c.dt_s > 0) || !std::isfinite(c.dt_s)) return ParameterError{"SimulationConfig.dt_s", "must be > 0"};
  if (!(c.baseline_m >= 0) || !std::isfinite(c.baseline_m))
    return ParameterError{"SimulationConfig.baseline_m", "must be >= 0"};
  if (!(c.range_of_interest_m > 0)) return ParameterError{"SimulationConfig.range_of_interest_m", "must be > 0"};
  if (!(c.max_wait_for_ego_s >= 0)) return ParameterError{"SimulationConfig.max_wait_for_ego_s", "must be >= 0"};
  if (!(c.lane_change_s >= 0) || !std::isfinite(c.lane_change_s))
    return ParameterError{"SimulationConfig.lane_change_s", "must be >= 0"};
  if (auto error = validate(c.odometry)) return error;
  std::set<std::string> ids;
  for (const auto& o : c.static_obstacles) {
    const std::string key = "SimulationConfig.static_obstacles";
    if (o.id.empty()) return ParameterError{key, "an obstacle without id"};
    if (!ids.insert(o.id).second) return ParameterError{key, "duplicate id '" + o.id + "'"};
    if (!(o.length_m > 0 && o.width_m > 0 && o.height_m > 0))
      return ParameterError{key, "'" + o.id + "': length, width and height must be > 0"};
  }
  for (const auto& [id, profile] : c.speed_profiles) {
    const std::string key = "SimulationConfig.speed_profiles." + id;
    if (profile.knots.empty()) return ParameterError{key, "has no points"};
    for (size_t i = 0; i < profile.knots.size(); ++i) {
      if (!(profile.knots[i].second >= 0)) return ParameterError{key, "speeds must be >= 0"};
      if (i > 0 && !(profile.knots[i].first > profile.knots[i - 1].first))
        return ParameterError{key, "times must increase"};
    }
  }
  for (const auto& option : c.extra_sumo_options) {
    if (kForbiddenOptions.count(option))
      return ParameterError{"SimulationConfig.extra_sumo_options", "SUMO option '" + option + "' is not allowed here"};
  }
  return std::nullopt;
}

struct Simulation::State {
  SimulationConfig config;
  std::unique_ptr<ScratchDir> scratch;
  std::filesystem::path error_log;
  std::string ego;
  RoadGeometry road;
  Scenery scenery;
  std::vector<int> scenery_keys;
  OdometryModel odometry;
  bool first = true;
  int frame_index = 0;
  std::map<std::string, int> keys;  // "v:", "p:", "s:" + id -> key
  int next_key = 1;
  std::map<std::string, std::vector<Eigen::Vector2d>> lane_shapes;
  std::set<std::string> speed_mode_set;
  bool have_previous_heading = false;
  double previous_heading = 0;
  Eigen::Vector2d previous_front = Eigen::Vector2d::Zero();
  std::vector<WorldEvent> events;    // see Simulation::events()
  std::string end_reason;            // non-empty once the world has ended for the ego
  std::set<std::string> collided_with;  // collision partners already reported

  explicit State(const SimulationConfig& c) : config(c), odometry(c.odometry, c.seed) {}

  // Wraps a libsumo failure into one SimulationError line with SUMO's own error text.
  [[noreturn]] void fail(const std::string& what, const std::exception* cause) const {
    std::string message = what;
    if (cause) message += ": " + std::string(cause->what());
    std::error_code ec;
    if (std::filesystem::exists(error_log, ec)) {
      const std::string log = read_file_text(error_log);
      if (!log.empty()) message += " (" + log + ")";
    }
    throw SimulationError(message);
  }

  int key_for(const std::string& namespaced_id) {
    auto [it, inserted] = keys.emplace(namespaced_id, next_key);
    if (inserted) ++next_key;
    return it->second;
  }

  const std::vector<Eigen::Vector2d>& lane_shape(const std::string& lane) {
    auto it = lane_shapes.find(lane);
    if (it == lane_shapes.end()) it = lane_shapes.emplace(lane, to_points(libsumo::Lane::getShape(lane))).first;
    return it->second;
  }

  void read_road() {
    for (const std::string& lane : libsumo::Lane::getIDList()) {
      RoadGeometry::Lane out;
      out.id = lane;
      out.centreline = lane_shape(lane);
      out.width_m = libsumo::Lane::getWidth(lane);
      const auto allowed = libsumo::Lane::getAllowed(lane);
      out.is_sidewalk = allowed.size() == 1 && allowed.front() == "pedestrian";
      for (const auto& p : out.centreline) road.bounds.extend(p);
      road.lanes.push_back(std::move(out));
    }
    for (const std::string& junction : libsumo::Junction::getIDList()) {
      auto polygon = to_points(libsumo::Junction::getShape(junction));
      if (polygon.size() < 3) continue;
      for (const auto& p : polygon) road.bounds.extend(p);
      road.junctions.push_back(std::move(polygon));
    }
  }

  // The additional files SUMO loaded: the configuration's, then those of -a/--additional-files
  // options (which replace them, as in SUMO).
  std::vector<std::filesystem::path> additional_files() const {
    std::vector<std::filesystem::path> files = sumocfg_additional_files(config.sumocfg);
    const auto& extra = config.extra_sumo_options;
    for (std::size_t i = 0; i + 1 < extra.size(); ++i) {
      if (extra[i] != "-a" && extra[i] != "--additional-files") continue;
      files.clear();
      std::stringstream list(extra[i + 1]);
      for (std::string item; std::getline(list, item, ',');)
        if (!item.empty()) files.emplace_back(item);
    }
    return files;
  }

  // A SUMO param "height" (metres), when the object has one; throws when it is not a number > 0.
  std::optional<double> height_param(const std::string& what, const std::string& id, const std::string& value) const {
    if (value.empty()) return std::nullopt;
    const auto height = parse_height_m(value);
    if (!height)
      throw SimulationError(config.sumocfg.string() + ": " + what + " '" + id + "': param height '" + value +
                            "' is not a number > 0 (metres)");
    return height;
  }

  // Polygons and POIs (docs/scenery.md). Height: the SUMO param "height", else the XML attribute
  // `height`, else the type's default (polygons of flat types are not drawn; POIs default to
  // kPoiHeightM). Of identical outlines only the first id is drawn, at the greatest height. Keys
  // are given here, before any actor's, in id order.
  void read_scenery() {
    HeightAttributes attributes;
    try {
      attributes = read_height_attributes(additional_files());
    } catch (const SceneryError& e) {
      throw SimulationError(e.what());
    }
    std::vector<std::string> polygons = libsumo::Polygon::getIDList();
    std::sort(polygons.begin(), polygons.end());
    std::map<std::string, std::size_t> outline_index;  // outline -> index in scenery.polygons
    for (const std::string& id : polygons) {
      SceneryPolygon p;
      p.id = id;
      p.type = libsumo::Polygon::getType(id);
      std::optional<double> height = height_param("polygon", id, libsumo::Polygon::getParameter(id, "height"));
      if (!height) {
        const auto it = attributes.polygons.find(id);
        if (it != attributes.polygons.end()) height = it->second;
      }
      if (!height) height = default_polygon_height_m(p.type);
      if (!height) continue;  // flat: ground texture already covers it
      for (const auto& point : to_points(libsumo::Polygon::getShape(id)))
        if (p.outline.empty() || (point - p.outline.back()).norm() > 1e-9) p.outline.push_back(point);
      while (p.outline.size() > 1 && (p.outline.front() - p.outline.back()).norm() <= 1e-9) p.outline.pop_back();
      if (p.outline.size() < 3) continue;
      p.height_m = *height;
      // OSM often maps one outline twice (building.yes and shop.mall of the same ways): coplanar
      // walls of two ids would fight for every pixel. Identical outlines are drawn once: the first
      // id, at the greatest of their heights.
      std::ostringstream outline_text;
      outline_text.precision(17);
      for (const auto& point : p.outline) outline_text << point.x() << ',' << point.y() << ' ';
      const auto [same, inserted] = outline_index.emplace(outline_text.str(), scenery.polygons.size());
      if (!inserted) {
        SceneryPolygon& kept = scenery.polygons[same->second];
        kept.height_m = std::max(kept.height_m, p.height_m);  // keeps its id, type and key
        continue;
      }
      p.key = key_for("poly:" + id);
      scenery.polygons.push_back(std::move(p));
    }
    std::vector<std::string> pois = libsumo::POI::getIDList();
    std::sort(pois.begin(), pois.end());
    for (const std::string& id : pois) {
      SceneryPole p;
      p.id = id;
      p.type = libsumo::POI::getType(id);
      const auto position = libsumo::POI::getPosition(id);
      p.position = {position.x, position.y};
      std::optional<double> height = height_param("POI", id, libsumo::POI::getParameter(id, "height"));
      if (!height) {
        const auto it = attributes.pois.find(id);
        if (it != attributes.pois.end()) height = it->second;
      }
      p.height_m = height.value_or(kPoiHeightM);
      p.radius_m = kPoiRadiusM;
      p.key = key_for("poi:" + id);
      scenery.poles.push_back(std::move(p));
    }
    scenery_keys = scenery.keys();
  }

  bool ego_present() const {
    const auto ids = libsumo::Vehicle::getIDList();
    return std::find(ids.begin(), ids.end(), ego) != ids.end();
  }

  void apply_speed_profiles() {
    if (config.speed_profiles.empty()) return;
    const double next_time = libsumo::Simulation::getTime() + config.dt_s;
    for (const std::string& id : libsumo::Vehicle::getIDList()) {
      auto it = config.speed_profiles.find(id);
      if (it == config.speed_profiles.end()) continue;
      if (speed_mode_set.insert(id).second) libsumo::Vehicle::setSpeedMode(id, 0);  // no safety checks, exact speed
      libsumo::Vehicle::setSpeed(id, it->second.at(next_time));
    }
  }

  void step() {
    apply_speed_profiles();
    libsumo::Simulation::step();
  }

  // Ego heading and yaw rate. The heading: the fine lane shape's tangent (see path_geometry_at)
  // where it describes the motion, else the direction the front bumper moved over the last step.
  // SUMO's own angle follows its polyline segments, and the internal lanes of a junction are
  // coarse polylines (an S of a few vertices where a lane shifts), on which neither SUMO's angle nor
  // a circle through three vertices is the direction of motion: on game/cross.sumocfg (seed 4) the
  // heading was 6-16 deg off it for 0.3 s and the circle's yaw rate swung by +-2.3 rad/s, a camera
  // sliding sideways by up to 0.24 m a step that no odometry reports (test). So the lane's
  // tangent is kept only within kLaneTangentTrust of the step's direction (on a circle the step's
  // chord lies half the step's turn from the tangent: 0.2 deg on circular_static). Within it, a step
  // across the lane by more than kLaneDrift (a lane change over sim.lane_change_s) turns the heading
  // by that much from the lane's: the camera moves where it points. The yaw rate is the heading's
  // change over the step: odometry reports the rotation the camera made.
  EgoState read_ego() {
    constexpr double kLaneTangentTrust = 3.0 * M_PI / 180.0;
    constexpr double kLaneDrift = 0.5 * M_PI / 180.0;  // less across the lane: the lane's shape, SUMO's rounding
    constexpr double kMovingMps = 0.2;  // slower, the step's direction is that of SUMO's rounding
    constexpr double kJumpSlack_m = 0.25;  // a step longer than 1.5 x speed x dt and this is a jump
    EgoState e;
    e.id = ego;
    const auto position = libsumo::Vehicle::getPosition(ego);
    const double sumo_heading = heading_from_sumo_angle(libsumo::Vehicle::getAngle(ego));
    const double speed = libsumo::Vehicle::getSpeed(ego);
    const Eigen::Vector2d front(position.x, position.y);
    double heading = sumo_heading;
    double yaw_rate = 0;
    bool from_lane = false;
    double lane_curvature = 0;
    const std::string lane = libsumo::Vehicle::getLaneID(ego);
    if (!lane.empty()) {
      if (auto geometry = path_geometry_at(lane_shape(lane), front)) {
        const double deviation = std::remainder(geometry->heading_rad - sumo_heading, 2 * M_PI);
        if (std::abs(deviation) < 10.0 * M_PI / 180.0) {  // else: lane change, moveToXY, ... not on the lane's path
          heading = geometry->heading_rad;
          yaw_rate = speed * geometry->curvature_per_m;
          lane_curvature = geometry->curvature_per_m;
          from_lane = true;
        }
      }
    }
    if (have_previous_heading) {
      const Eigen::Vector2d moved = front - previous_front;
      const double step_m = moved.norm();
      if (step_m > 1.5 * speed * config.dt_s + kJumpSlack_m) {
        // Further than its speed drives it: SUMO's lane changes are instantaneous where
        // --lanechange.duration is 0, and the camera jumps a lane across, which is no motion of a
        // car and no odometry reports (the heading stays the lane's or SUMO's).
        const Eigen::Vector2d left(-std::sin(previous_heading), std::cos(previous_heading));
        events.push_back({frame_index, "the ego '" + ego + "' jumped " + seconds_text(std::abs(moved.dot(left))) +
                                           " m sideways in one step at t=" + seconds_text(libsumo::Simulation::getTime()) +
                                           " s (frame " + std::to_string(frame_index) +
                                           "; SUMO changes lanes in one step where --lanechange.duration is 0, sim.lane_change_s): no "
                                           "odometry reports it, so every object seen jumps across the image there"});
      } else if (step_m > kMovingMps * config.dt_s) {
        const double step_heading = std::atan2(moved.y(), moved.x());
        // Along the lane a step's chord lies half the lane's turn over the step behind its tangent;
        // what remains is motion across the lane: a lane change, which SUMO drives at a constant
        // sideways speed (0.64 m/s over 5 s), 1-3 deg off the lane at road speeds.
        const double across =
            from_lane ? std::remainder(step_heading + 0.5 * lane_curvature * step_m - heading, 2 * M_PI) : 0.0;
        if (!from_lane || std::abs(across) > kLaneTangentTrust) heading = step_heading;
        else if (std::abs(across) > kLaneDrift) heading += across;
      }
      yaw_rate = std::remainder(heading - previous_heading, 2 * M_PI) / config.dt_s;
    }
    previous_heading = heading;
    previous_front = front;
    have_previous_heading = true;
    e.front = {front.x(), front.y(), heading};
    e.rig = rig_pose_from_front(e.front, config.baseline_m);
    e.yaw_rate_rps = yaw_rate;
    e.speed_mps = offset_point_speed(speed, yaw_rate, 0.5 * config.baseline_m);
    e.length_m = libsumo::Vehicle::getLength(ego);
    e.width_m = libsumo::Vehicle::getWidth(ego);
    e.height_m = libsumo::Vehicle::getHeight(ego);
    return e;
  }

  void add_actor(std::vector<Actor>& actors, const EgoTransform& to_ego, const Eigen::Vector2d& rig_origin,
                 Actor a) {
    a.velocity_world = a.speed_mps * direction(a.heading_world_rad);
    if ((a.centre_world - rig_origin).norm() > config.range_of_interest_m) return;
    a.centre_ego = to_ego.point_to_ego(a.centre_world);
    a.heading_ego_rad = to_ego.heading_to_ego(a.heading_world_rad);
    a.velocity_ego = to_ego.vector_to_ego(a.velocity_world);
    actors.push_back(std::move(a));
  }

  Frame read_frame() {
    Frame f;
    f.index = frame_index;
    f.time_s = libsumo::Simulation::getTime();
    f.ego = read_ego();
    f.odometry = odometry.measure(f.ego.speed_mps, f.ego.yaw_rate_rps);
    const EgoTransform to_ego(f.ego.rig);
    const Eigen::Vector2d rig_origin(f.ego.rig.x, f.ego.rig.y);

    for (const auto& o : config.static_obstacles) {
      Actor a;
      a.id = o.id;
      a.key = key_for("s:" + o.id);
      a.type = ActorType::kStaticObstacle;
      a.subtype = o.type;
      a.centre_world = {o.x, o.y};
      a.heading_world_rad = o.heading_rad;
      a.length_m = o.length_m;
      a.width_m = o.width_m;
      a.height_m = o.height_m;
      add_actor(f.actors, to_ego, rig_origin, a);
    }
    for (const std::string& id : libsumo::Vehicle::getIDList()) {
      const int key = key_for("v:" + id);  // keyed at first sight, in or out of range: stable keys
      if (id == ego) continue;
      Actor a;
      a.id = id;
      a.key = key;
      // getStopState bits (TraCI): 1 = stopped, 2 = parking.
      const int stop_state = libsumo::Vehicle::getStopState(id);
      a.type = (stop_state & 1) && (stop_state & 2) ? ActorType::kParkedVehicle : ActorType::kVehicle;
      a.subtype = libsumo::Vehicle::getTypeID(id);
      const auto p = libsumo::Vehicle::getPosition(id);
      a.heading_world_rad = heading_from_sumo_angle(libsumo::Vehicle::getAngle(id));
      a.length_m = libsumo::Vehicle::getLength(id);
      a.width_m = libsumo::Vehicle::getWidth(id);
      a.height_m = libsumo::Vehicle::getHeight(id);
      a.speed_mps = a.type == ActorType::kParkedVehicle ? 0.0 : libsumo::Vehicle::getSpeed(id);
      a.centre_world = box_centre_from_front({p.x, p.y}, a.heading_world_rad, a.length_m);
      add_actor(f.actors, to_ego, rig_origin, a);
    }
    for (const std::string& id : libsumo::Person::getIDList()) {
      const int key = key_for("p:" + id);
      if (!libsumo::Person::getVehicle(id).empty()) continue;  // riding: inside its vehicle's box
      Actor a;
      a.id = id;
      a.key = key;
      a.type = ActorType::kPedestrian;
      a.subtype = libsumo::Person::getTypeID(id);
      const auto p = libsumo::Person::getPosition(id);
      a.heading_world_rad = heading_from_sumo_angle(libsumo::Person::getAngle(id));
      a.length_m = libsumo::Person::getLength(id);
      a.width_m = libsumo::Person::getWidth(id);
      a.height_m = libsumo::Person::getHeight(id);
      a.speed_mps = libsumo::Person::getSpeed(id);
      // Persons, like vehicles, are referenced at their front (SUMO draws them backwards from it).
      a.centre_world = box_centre_from_front({p.x, p.y}, a.heading_world_rad, a.length_m);
      add_actor(f.actors, to_ego, rig_origin, a);
    }
    std::sort(f.actors.begin(), f.actors.end(), [](const Actor& l, const Actor& r) { return l.key < r.key; });
    f.scenery_keys = scenery_keys;
    return f;
  }

  // Steps until the ego is on the road. SUMO runs with --no-warnings, so what it would have warned
  // about the ego is said here: a vehicle that is due but cannot be inserted (its departure lane or
  // position stays occupied) is "pending"; the first step it is pending is its scheduled departure.
  void wait_for_ego() {
    const double deadline = libsumo::Simulation::getTime() + config.max_wait_for_ego_s;
    double pending_since = -1;
    while (true) {
      step();
      if (ego.empty()) {
        const auto departed = libsumo::Simulation::getDepartedIDList();
        if (!departed.empty()) ego = departed.front();
      }
      const double now = libsumo::Simulation::getTime();
      if (!ego.empty() && ego_present()) {
        if (pending_since >= 0 && now - pending_since > config.dt_s + 1e-6) {
          events.push_back({0, "the ego '" + ego + "' departed at t=" + seconds_text(now) + " s, " +
                           seconds_text(now - pending_since) + " s after it was due (t=" + seconds_text(pending_since) +
                           " s): SUMO could not insert it earlier because its departure lane or position was occupied"});
        }
        return;
      }
      if (!ego.empty() && pending_since < 0) {
        const auto pending = libsumo::Simulation::getPendingVehicles();
        if (std::find(pending.begin(), pending.end(), ego) != pending.end()) pending_since = now - config.dt_s;  // due in the step just made
      }
      const double end = libsumo::Simulation::getEndTime();  // < 0: the configuration has none
      if (libsumo::Simulation::getMinExpectedNumber() == 0 || now > deadline || (end >= 0 && now >= end - 1e-9)) {
        std::string what = ego.empty() ? std::string("no vehicle departs") : "ego vehicle '" + ego + "' never appears in the simulation";
        if (pending_since >= 0) {
          what = "ego vehicle '" + ego + "' was due at t=" + seconds_text(pending_since) +
                 " s but SUMO could not insert it (its departure lane or position stays occupied; try another departPos or depart time)";
        }
        throw SimulationError(config.sumocfg.string() + ": " + what + " (waited until t=" + seconds_text(now) +
                              " s, sumo.max_wait_for_ego_s " + seconds_text(config.max_wait_for_ego_s) + ")");
      }
    }
  }

  // After a step: what happened to the ego. Collisions are reported once per partner; an ego that
  // is gone (arrived, removed, or teleporting, which takes it off the road) ends the world.
  void observe_ego() {
    const double now = libsumo::Simulation::getTime();
    for (const auto& c : libsumo::Simulation::getCollisions()) {
      if (c.collider != ego && c.victim != ego) continue;
      const std::string other = c.collider == ego ? c.victim : c.collider;
      if (!collided_with.insert(other).second) continue;
      events.push_back({frame_index, "the ego '" + ego + "' collided with '" + other + "' at t=" + seconds_text(now) +
                                         " s (frame " + std::to_string(frame_index) + ", SUMO collision type " + c.type +
                                         ", lane " + c.lane + ")"});
    }
    const auto teleporting = libsumo::Simulation::getStartingTeleportIDList();
    const bool teleported = std::find(teleporting.begin(), teleporting.end(), ego) != teleporting.end();
    if (!teleported && ego_present()) return;
    const auto arrived = libsumo::Simulation::getArrivedIDList();
    const bool arrived_now = std::find(arrived.begin(), arrived.end(), ego) != arrived.end();
    std::string how = teleported ? "was teleported by SUMO (a jam's time-to-teleport or a collision; a teleported camera sees another world)"
                      : arrived_now ? "reached the end of its route"
                                    : "left the simulation";
    end_reason = "the ego '" + ego + "' " + how + " at t=" + seconds_text(now) + " s; the run ends after " +
                 std::to_string(frame_index) + " frames";
    events.push_back({frame_index, end_reason, true});
  }
};

Simulation::Simulation(const SimulationConfig& config) {
  if (auto error = validate(config)) throw SimulationError("invalid simulation config: " + error->text());
  if (g_simulation_active.exchange(true)) {
    throw SimulationError("another Simulation is still open (libsumo runs one simulation per process)");
  }
  try {
    state_ = std::make_unique<State>(config);
    state_->ego = config.ego_id;
    state_->scratch = std::make_unique<ScratchDir>();
    state_->error_log = state_->scratch->error_log();
    load_sumo(config, *state_->scratch);
    try {
      state_->read_road();
      state_->read_scenery();
      state_->wait_for_ego();
    } catch (const SimulationError&) {
      throw;
    } catch (const std::exception& e) {
      state_->fail(config.sumocfg.string() + ": SUMO error while starting", &e);
    }
  } catch (...) {
    try {
      if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close();
    } catch (...) {
    }
    state_.reset();  // its scratch folder with it
    g_simulation_active = false;
    throw;
  }
}

Simulation::~Simulation() {
  try {
    if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close();
  } catch (...) {
    // Closing a simulation that SUMO already ended: nothing left to release.
  }
  state_.reset();  // SUMO closed: its scratch folder can go
  g_simulation_active = false;
}

std::optional<Frame> Simulation::try_next() {
  State& s = *state_;
  if (!s.end_reason.empty()) return std::nullopt;
  try {
    if (!s.first) {
      s.step();
      ++s.frame_index;
      s.observe_ego();
      if (!s.end_reason.empty()) return std::nullopt;
    }
    s.first = false;
    return s.read_frame();
  } catch (const SimulationError&) {
    throw;
  } catch (const std::exception& e) {
    s.fail(s.config.sumocfg.string() + ": SUMO error at frame " + std::to_string(s.frame_index), &e);
  }
}

Frame Simulation::next() {
  if (auto frame = try_next()) return std::move(*frame);
  throw SimulationError(state_->config.sumocfg.string() + ": " + state_->end_reason);
}

const std::vector<WorldEvent>& Simulation::events() const { return state_->events; }
const std::string& Simulation::end_reason() const { return state_->end_reason; }

const RoadGeometry& Simulation::road() const { return state_->road; }
const Scenery& Simulation::scenery() const { return state_->scenery; }
const std::string& Simulation::ego_id() const { return state_->ego; }
const SimulationConfig& Simulation::config() const { return state_->config; }

TrackRecording record_tracks(const SimulationConfig& config, double horizon_s, double horizon_if_no_end_s,
                             std::size_t max_actor_samples) {
  if (auto error = validate(config)) throw SimulationError("invalid simulation config: " + error->text());
  if (g_simulation_active.exchange(true)) {
    throw SimulationError("another Simulation is still open (libsumo runs one simulation per process)");
  }
  struct Closer {  // closes SUMO, removes its scratch folder and frees the slot however this ends
    std::unique_ptr<ScratchDir> scratch;
    ~Closer() {
      try {
        if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close();
      } catch (...) {
      }
      scratch.reset();
      g_simulation_active = false;
    }
  } closer;
  closer.scratch = std::make_unique<ScratchDir>();
  const std::filesystem::path error_log = closer.scratch->error_log();
  load_sumo(config, *closer.scratch);
  TrackRecording out;
  try {
    const double end = libsumo::Simulation::getEndTime();
    out.end_time_s = end > 0 ? end : -1;
    const double horizon = out.end_time_s >= 0 ? horizon_s : std::min(horizon_s, horizon_if_no_end_s);
    double limit = out.end_time_s;  // < 0: none yet
    const double eps = 1e-6;
    bool started = false;
    std::size_t samples = 0;
    const double begin = libsumo::Simulation::getTime();
    std::map<std::string, std::size_t> departure;
    while (true) {
      if (limit >= 0 && libsumo::Simulation::getTime() + config.dt_s > limit + eps) {
        out.horizon_reached = out.end_time_s < 0 || limit < out.end_time_s - eps;
        break;
      }
      if (!started && libsumo::Simulation::getTime() - begin > config.max_wait_for_ego_s + eps) {
        out.limit_reached = "no vehicle or person appeared in the first " + seconds_text(config.max_wait_for_ego_s) +
                            " s (sumo.max_wait_for_ego_s)";
        break;
      }
      if (samples > max_actor_samples) {
        out.limit_reached = "the pre-pass stopped at t=" + seconds_text(libsumo::Simulation::getTime()) + " s after " +
                            std::to_string(samples) + " actor-steps (limit " + std::to_string(max_actor_samples) +
                            ": docs/limits.md)";
        break;
      }
      libsumo::Simulation::step();
      TrackStep step;
      step.time_s = libsumo::Simulation::getTime();
      // Vehicles in departure order (getIDList is sorted by id), so the list order breaks ties.
      for (const std::string& id : libsumo::Simulation::getDepartedIDList()) departure.emplace(id, departure.size());
      std::vector<std::string> vehicles = libsumo::Vehicle::getIDList();
      std::stable_sort(vehicles.begin(), vehicles.end(), [&](const std::string& a, const std::string& b) {
        const auto ia = departure.find(a), ib = departure.find(b);
        return (ia == departure.end() ? SIZE_MAX : ia->second) < (ib == departure.end() ? SIZE_MAX : ib->second);
      });
      for (const std::string& id : vehicles) {
        const auto p = libsumo::Vehicle::getPosition(id);
        step.actors.push_back({id, true, p.x, p.y, heading_from_sumo_angle(libsumo::Vehicle::getAngle(id)),
                               libsumo::Vehicle::getLength(id), libsumo::Vehicle::getSpeed(id)});
      }
      for (const std::string& id : libsumo::Person::getIDList()) {
        if (!libsumo::Person::getVehicle(id).empty()) continue;  // riding: inside its vehicle
        const auto p = libsumo::Person::getPosition(id);
        step.actors.push_back({id, false, p.x, p.y, heading_from_sumo_angle(libsumo::Person::getAngle(id)),
                               libsumo::Person::getLength(id), libsumo::Person::getSpeed(id)});
      }
      if (!started && !step.actors.empty()) {  // the horizon counts from the first actor
        started = true;
        if (std::isfinite(horizon)) limit = limit >= 0 ? std::min(limit, step.time_s + horizon) : step.time_s + horizon;
      }
      samples += step.actors.size();
      out.steps.push_back(std::move(step));
      if (libsumo::Simulation::getMinExpectedNumber() == 0) break;
    }
  } catch (const SimulationError&) {
    throw;
  } catch (const std::exception& e) {
    std::string message = config.sumocfg.string() + ": SUMO error in the ego pre-pass: " + e.what();
    std::error_code ec;
    if (std::filesystem::exists(error_log, ec)) {
      const std::string log = read_file_text(error_log);
      if (!log.empty()) message += " (" + log + ")";
    }
    throw SimulationError(message);
  }
  return out;
}

}  // namespace pgt::sim
