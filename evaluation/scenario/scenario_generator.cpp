#include "evaluation/scenario/scenario_generator.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "evaluation/io/process.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector2d;

constexpr double kKmh = 3.6;
constexpr double kDegToRad = M_PI / 180.0;
// Both vehicles (the sim reads them back from SUMO).
constexpr double kCarLength_m = 4.5, kCarWidth_m = 1.8, kCarHeight_m = 1.5;
constexpr double kRoadBeyond_m = 60;       // road before the first and after the last position of each car
constexpr double kLaneWidth_m = 3.5;
constexpr double kMaxRun_s = 20;           // a target that barely moves in the ego frame: 20 s centred on its path point
constexpr double kNearAxis_deg = 20;       // straight_path: offset "auto" puts these headings in an adjacent lane
constexpr double kLeadBeforeChange_s = 1.5, kTailAfterChange_s = 2.5;  // lane_change: run around the manoeuvre

std::string scenario_file(const Scenario& s) { return (s.dir / "scenario.yaml").string(); }

std::string number_text(double v) {
  std::ostringstream out;
  out << std::setprecision(10) << v;
  return out.str();
}

std::string fixed(double v) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(6) << (std::abs(v) < 5e-7 ? 0.0 : v);
  return out.str();
}

double wrap360(double deg) {
  const double d = std::fmod(deg, 360.0);
  return d < 0 ? d + 360.0 : d;
}

// The parameters as numbers ("auto" as NaN), each present: fill_parameter_defaults ran at load.
std::map<std::string, double> numbers(const Scenario& s) {
  std::map<std::string, double> out;
  for (const auto& [name, text] : s.parameters) {
    std::string why;
    const std::optional<double> v = text == "auto" ? std::numeric_limits<double>::quiet_NaN() : params::parse_value<double>(text, why);
    if (!v) throw std::invalid_argument(why);
    out[name] = *v;
  }
  return out;
}

[[noreturn]] void fail(const Scenario& s, const std::string& keys, const std::string& what) {
  throw ScenarioError(scenario_file(s) + ": " + keys + ": " + what);
}

double arc_length(const std::vector<Vector2d>& line, std::size_t up_to_vertex) {
  double a = 0;
  for (std::size_t i = 1; i <= up_to_vertex && i < line.size(); ++i) a += (line[i] - line[i - 1]).norm();
  return a;
}

// The ego: front bumper at (0, 0) facing north at frame 0, on a straight road north.
GeneratedVehicle ego_vehicle(double speed_mps, int frames, double dt) {
  GeneratedVehicle ego;
  ego.id = "ego";
  ego.road = {{0, -kRoadBeyond_m}, {0, speed_mps * (frames - 1) * dt + kRoadBeyond_m}};
  ego.depart_pos_m = kRoadBeyond_m;
  ego.speed_mps = speed_mps;
  return ego;
}

GeneratedWorld plan_straight_path(const Scenario& s, const GroundView& view) {
  auto p = numbers(s);
  const double heading_deg = wrap360(p.at("heading_deg"));
  const double h = heading_deg * kDegToRad;
  const Vector2d dir(std::cos(h), std::sin(h));
  const double v_t = p.at("speed_kmh") / kKmh, v_e = p.at("ego_speed_kmh") / kKmh;
  double offset = p.at("offset_m");
  if (std::isnan(offset)) {
    const double from_axis = std::min(std::abs(std::remainder(heading_deg - 90, 360.0)),
                                      std::abs(std::remainder(heading_deg - 270, 360.0)));
    // Nearly along the axis the path would run through the ego: an adjacent lane, on the side the
    // path slants away from (moving away to the right, 70-90 deg: its past lies to the left).
    offset = from_axis > kNearAxis_deg ? 0.0 : (dir.x() * dir.y() > 1e-12 ? -kLaneWidth_m : kLaneWidth_m);
  }
  const Vector2d point(offset, p.at("distance_m"));
  const Vector2d relative = v_t * dir - Vector2d(0, v_e);  // ego-frame velocity of the target
  auto chord = time_in_view(view, point, relative);
  if (!chord) {
    std::ostringstream what;
    what << "the target's path (through x " << offset << " m, z " << point.y() << " m at " << heading_deg
         << " deg, " << relative.norm() << " m/s relative to the ego) never enters the camera's view";
    fail(s, "param.distance_m, param.offset_m", what.str());
  }
  chord->first = std::max(chord->first, -0.5 * kMaxRun_s);
  chord->second = std::min(chord->second, 0.5 * kMaxRun_s);
  // From its front entering the view to its rear leaving it, about.
  const double margin = relative.norm() > 0 ? std::min(1.0, 0.5 * kCarLength_m / relative.norm()) : 1.0;
  const double start = chord->first - margin, end = chord->second + margin;  // s, relative to the path point

  GeneratedWorld w;
  GeneratedVehicle& target = w.vehicles.emplace_back();
  target.id = "target";
  w.frames = static_cast<int>(std::ceil((end - start) / s.dt - 1e-9)) + 1;
  const double t_point = -start;  // time of the path point after frame 0
  // Ego frame at time t: world = (x - baseline/2, v_e t + z) (the rig is baseline/2 left of the front bumper).
  const Vector2d centre_at_point(point.x() - 0.5 * s.camera.baseline_m, v_e * t_point + point.y());
  const Vector2d centre_first = centre_at_point - v_t * t_point * dir;
  const Vector2d centre_last = centre_at_point + v_t * ((w.frames - 1) * s.dt - t_point) * dir;
  target.road = {centre_first - kRoadBeyond_m * dir, centre_last + kRoadBeyond_m * dir};
  target.depart_pos_m = kRoadBeyond_m + 0.5 * kCarLength_m;
  target.speed_mps = v_t;
  w.ego = ego_vehicle(v_e, w.frames, s.dt);
  const int at_point = static_cast<int>(std::lround(t_point / s.dt));
  const int mid_view = static_cast<int>(std::lround((0.5 * (chord->first + chord->second) - start) / s.dt));
  w.panel_frames = {std::min(at_point, mid_view), std::max(at_point, mid_view)};
  w.parameters = s.parameters;
  w.parameters["heading_deg"] = number_text(heading_deg);
  w.parameters["offset_m"] = number_text(offset);
  return w;
}

GeneratedWorld plan_lane_change(const Scenario& s, const GroundView& view) {
  const auto p = numbers(s);
  const double v_e = p.at("ego_speed_kmh") / kKmh, v_t = p.at("speed_kmh") / kKmh;
  const double gap = p.at("gap_m"), lane = p.at("offset_m"), change = p.at("change_s");
  const double run = kLeadBeforeChange_s + change + kTailAfterChange_s;
  const double t_mid = kLeadBeforeChange_s + 0.5 * change;
  // Halfway through the change its centre is halfway between the lanes, `gap` ahead of the rig.
  const Vector2d mid_ego(0.5 * lane + 0.5 * s.camera.baseline_m, gap);
  if (!view.contains(mid_ego)) {
    std::ostringstream what;
    what << "halfway through its lane change the target (x " << mid_ego.x() << " m, z " << gap
         << " m) is outside the camera's view";
    fail(s, "param.gap_m, param.offset_m", what.str());
  }
  GeneratedWorld w;
  GeneratedVehicle& target = w.vehicles.emplace_back();
  target.id = "target";
  w.frames = static_cast<int>(std::lround(run / s.dt)) + 1;
  // The road: the adjacent lane, a half cosine over the length the car covers in change_s, the ego's lane.
  const double length = v_t * change, y_mid = v_e * t_mid + gap;
  const double y1 = y_mid - 0.5 * length, y_start = y1 - v_t * t_mid - kRoadBeyond_m;
  const int pieces = 2 * std::max(8, static_cast<int>(std::ceil(length / 1.0)));  // even: the midpoint is a vertex
  std::vector<Vector2d>& road = target.road;
  road.emplace_back(lane, y_start);
  for (int i = 0; i <= pieces; ++i) {
    const double f = static_cast<double>(i) / pieces;
    road.emplace_back(lane * 0.5 * (1 + std::cos(M_PI * f)), y1 + f * length);
  }
  road.emplace_back(0.0, y1 + length + v_t * (run - t_mid) + kRoadBeyond_m + 10);  // ends past the ego's road
  const double arc_mid = arc_length(road, 1 + static_cast<std::size_t>(pieces / 2));
  target.depart_pos_m = arc_mid - v_t * t_mid + 0.5 * kCarLength_m;
  target.speed_mps = v_t;
  w.ego = ego_vehicle(v_e, w.frames, s.dt);
  for (const double t : {kLeadBeforeChange_s, t_mid, kLeadBeforeChange_s + change})
    w.panel_frames.push_back(static_cast<int>(std::lround(t / s.dt)));
  w.parameters = s.parameters;
  return w;
}

// A car driving straight north (heading +1) or south (-1) in a lane at world x = lane_x, its centre
// at ego-frame range z0 at frame 0, and where the camera sees it.
struct LaneCar {
  GeneratedVehicle vehicle;
  double lane_x = 0, z0 = 0, heading = 1;
  std::optional<std::pair<double, double>> chord;  // times in view after frame 0 (of its centre)
};

LaneCar lane_car(const std::string& id, double lane_x, double z0, double heading, double speed_mps, double ego_mps,
                 const Scenario& s, const GroundView& view) {
  LaneCar car;
  car.vehicle.id = id;
  car.vehicle.speed_mps = speed_mps;
  car.lane_x = lane_x;
  car.z0 = z0;
  car.heading = heading;
  // Ego frame: x from the left camera, baseline/2 left of the ego's front bumper (world x 0).
  car.chord = time_in_view(view, Vector2d(lane_x + 0.5 * s.camera.baseline_m, z0),
                           Vector2d(0, heading * speed_mps - ego_mps));
  return car;
}

// Its road through the run (frames 0 .. frames - 1), kRoadBeyond_m before and after.
void lay_road(LaneCar& car, int frames, double dt) {
  const Vector2d dir(0, car.heading);
  const Vector2d first(car.lane_x, car.z0);  // world = ego frame at frame 0, less baseline/2
  const Vector2d last = first + car.vehicle.speed_mps * (frames - 1) * dt * dir;
  car.vehicle.road = {first - kRoadBeyond_m * dir, last + kRoadBeyond_m * dir};
  car.vehicle.depart_pos_m = kRoadBeyond_m + 0.5 * kCarLength_m;
}

GeneratedWorld plan_highway(const Scenario& s, const GroundView& view) {
  const auto p = numbers(s);
  const double v_e = p.at("ego_speed_kmh") / kKmh;
  const double v_a = p.at("ahead_speed_kmh") / kKmh, v_ov = p.at("overtake_speed_kmh") / kKmh;
  const double v_on = p.at("oncoming_speed_kmh") / kKmh;
  const double offset_on = p.at("oncoming_offset_m"), enter_on = p.at("oncoming_enter_s");
  std::vector<LaneCar> cars;
  cars.push_back(lane_car("ahead", 0.0, p.at("gap_m") + 0.5 * kCarLength_m, 1, v_a, v_e, s, view));
  cars.push_back(lane_car("overtaker", -kLaneWidth_m, p.at("overtake_start_m"), 1, v_ov, v_e, s, view));
  // The oncoming car: placed so that its centre enters the view at oncoming_enter_s. Where a car in
  // its lane at the grid's far end would be in view, and when it entered, relative to that moment:
  const double closing = v_on + v_e;
  if (closing <= 0) fail(s, "param.oncoming_speed_kmh, param.ego_speed_kmh", "the oncoming car does not move relative to the ego");
  const Vector2d far(offset_on + 0.5 * s.camera.baseline_m, view.z_max_m);
  const auto far_chord = time_in_view(view, far, Vector2d(0, -closing));
  if (!far_chord || !(far_chord->second > 0)) {
    std::ostringstream what;
    what << "a car in the oncoming lane (x " << far.x() << " m from the camera) never enters the camera's view (the grid's x "
         << view.x_min_m << " to " << view.x_max_m << " m: tracker.grid.x_min_m)";
    fail(s, "param.oncoming_offset_m", what.str());
  }
  // Entering at enter_on: at the far end at enter_on - far_chord->first, z0 = z_max + closing (that time).
  cars.push_back(lane_car("oncoming", offset_on, view.z_max_m + closing * (enter_on - far_chord->first), -1, v_on, v_e, s,
                          view));

  // The run: from frame 0 until the last car that leaves the view has left it (its centre out, plus
  // the time to move half its length, at most 1 s), at most kMaxRun_s.
  const char* keys[] = {"param.gap_m, param.ahead_speed_kmh", "param.overtake_start_m, param.overtake_speed_kmh",
                        "param.oncoming_enter_s"};
  double end = 0;
  bool leaves = false;
  for (const LaneCar& car : cars) {
    if (!car.chord || std::isinf(car.chord->second)) continue;
    const double relative = std::abs(car.heading * car.vehicle.speed_mps - v_e);
    end = std::max(end, car.chord->second + std::min(1.0, 0.5 * kCarLength_m / relative));
    leaves = true;
  }
  end = leaves ? std::min(end, kMaxRun_s) : kMaxRun_s;
  for (std::size_t i = 0; i < cars.size(); ++i) {
    const auto& chord = cars[i].chord;
    if (!chord || !(chord->second > 0) || !(chord->first < end)) {
      std::ostringstream what;
      what << "vehicle " << cars[i].vehicle.id << " is never in the camera's view in the run's " << end << " s";
      fail(s, keys[i], what.str());
    }
  }
  GeneratedWorld w;
  w.frames = static_cast<int>(std::ceil(end / s.dt - 1e-9)) + 1;
  w.ego = ego_vehicle(v_e, w.frames, s.dt);
  for (LaneCar& car : cars) {
    lay_road(car, w.frames, s.dt);
    w.vehicles.push_back(car.vehicle);
  }
  // Panels: the overtaker a quarter and three quarters through its time in view, the oncoming car
  // halfway through its own (all three cars in view there, by default).
  auto frame_at = [&](double t) {
    return static_cast<int>(std::lround(std::clamp(t, 0.0, (w.frames - 1) * s.dt) / s.dt));
  };
  auto through = [&](const LaneCar& car, double f) {
    const double a = std::max(car.chord->first, 0.0), b = std::min(car.chord->second, end);
    return frame_at(a + f * (b - a));
  };
  w.panel_frames = {through(cars[1], 0.25), through(cars[2], 0.5), through(cars[1], 0.75)};
  std::sort(w.panel_frames.begin(), w.panel_frames.end());
  w.panel_frames.erase(std::unique(w.panel_frames.begin(), w.panel_frames.end()), w.panel_frames.end());
  w.parameters = s.parameters;
  return w;
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

std::string shape(const std::vector<Vector2d>& line) {
  std::string out;
  for (const auto& p : line) out += (out.empty() ? "" : " ") + fixed(p.x()) + "," + fixed(p.y());
  return out;
}

}  // namespace

const GeneratedVehicle& GeneratedWorld::vehicle(const std::string& id) const {
  for (const GeneratedVehicle& v : vehicles)
    if (v.id == id) return v;
  throw std::out_of_range("no generated vehicle '" + id + "'");
}

bool GroundView::contains(const Vector2d& p) const {
  return p.x() >= x_min_m && p.x() <= x_max_m && p.y() >= z_min_m && p.y() <= z_max_m && p.x() >= tan_left * p.y() &&
         p.x() <= tan_right * p.y();
}

GroundView ground_view(const grid::GridGeometry& grid, const stereo::StereoCamera& camera) {
  GroundView v;
  v.x_min_m = grid.x_min_m;
  v.x_max_m = grid.x_max_m();
  v.z_min_m = grid.z_min_m;
  v.z_max_m = std::min(grid.z_max_m(), camera.max_range_m);
  const double cx = camera.principal_u();
  v.tan_left = -(cx + 0.5) / camera.focal_px;
  v.tan_right = (camera.width - 0.5 - cx) / camera.focal_px;
  return v;
}

std::optional<std::pair<double, double>> time_in_view(const GroundView& v, const Vector2d& p, const Vector2d& u) {
  // Liang-Barsky: each side of the view is a half-plane a . r + b >= 0, linear in s along the line.
  const std::pair<Vector2d, double> sides[] = {{{1, 0}, -v.x_min_m},        {{-1, 0}, v.x_max_m},
                                               {{0, 1}, -v.z_min_m},        {{0, -1}, v.z_max_m},
                                               {{1, -v.tan_left}, 0.0},     {{-1, v.tan_right}, 0.0}};
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  for (const auto& [a, b] : sides) {
    const double at_p = a.dot(p) + b, rate = a.dot(u);
    if (std::abs(rate) < 1e-12) {
      if (at_p < 0) return std::nullopt;
    } else if (rate > 0) {
      lo = std::max(lo, -at_p / rate);
    } else {
      hi = std::min(hi, -at_p / rate);
    }
  }
  if (!(lo < hi)) return std::nullopt;
  return std::make_pair(lo, hi);
}

std::optional<GeneratedWorld> plan_generated_world(const Scenario& s, const grid::GridGeometry& grid) {
  if (s.generator.empty()) return std::nullopt;
  const GroundView view = ground_view(grid, s.camera);
  if (s.generator == "straight_path") return plan_straight_path(s, view);
  if (s.generator == "lane_change") return plan_lane_change(s, view);
  if (s.generator == "highway") return plan_highway(s, view);
  fail(s, "sumo.generator", "no generator '" + s.generator + "'");
}

Scenario with_generated_inputs(Scenario s, const GeneratedWorld& w, const fs::path& dir) {
  fs::create_directories(dir);
  const std::string name = "generated";
  std::ostringstream nodes, edges, routes;
  nodes << "<!-- " << s.generator << " for " << scenario_file(s) << " -->\n<nodes>\n";
  edges << "<edges>\n";
  std::vector<const GeneratedVehicle*> vehicles = {&w.ego};
  double fastest = 0;
  for (const GeneratedVehicle& v : w.vehicles) vehicles.push_back(&v);
  for (const GeneratedVehicle* v : vehicles) fastest = std::max(fastest, v->speed_mps);
  // SUMO's speed limits (the road's, the vType's): 42 m/s, or above the fastest vehicle.
  const std::string max_speed = fastest < 41 ? "42" : number_text(std::ceil(fastest) + 1);
  for (const GeneratedVehicle* v : vehicles) {
    const std::string& id = v->id;
    const Vector2d a = v->road.front(), b = v->road.back();
    nodes << "  <node id=\"" << id << "_start\" x=\"" << fixed(a.x()) << "\" y=\"" << fixed(a.y()) << "\"/>\n"
          << "  <node id=\"" << id << "_end\" x=\"" << fixed(b.x()) << "\" y=\"" << fixed(b.y()) << "\"/>\n";
    edges << "  <edge id=\"" << id << "_road\" from=\"" << id << "_start\" to=\"" << id
          << "_end\" numLanes=\"1\" width=\"" << kLaneWidth_m << "\" speed=\"" << max_speed << "\" spreadType=\"center\" shape=\""
          << shape(v->road) << "\"/>\n";
  }
  nodes << "</nodes>\n";
  edges << "</edges>\n";
  routes << "<routes>\n  <vType id=\"car\" vClass=\"passenger\" length=\"" << kCarLength_m << "\" width=\"" << kCarWidth_m
         << "\" height=\"" << kCarHeight_m << "\" maxSpeed=\"" << max_speed << "\" sigma=\"0\" speedDev=\"0\"/>\n";
  for (const GeneratedVehicle* v : vehicles) {
    const std::string& id = v->id;
    routes << "  <route id=\"" << id << "_route\" edges=\"" << id << "_road\"/>\n"
           << "  <vehicle id=\"" << id << "\" type=\"car\" route=\"" << id << "_route\" depart=\"0\" departPos=\""
           << fixed(v->depart_pos_m) << "\" departSpeed=\"" << fixed(v->speed_mps) << "\"/>\n";
  }
  routes << "</routes>\n";
  write_file(dir / (name + ".nod.xml"), nodes.str());
  write_file(dir / (name + ".edg.xml"), edges.str());
  write_file(dir / (name + ".rou.xml"), routes.str());
  write_file(dir / (name + ".sumocfg"), "<configuration>\n  <input>\n    <net-file value=\"" + name +
                                            ".net.xml\"/>\n    <route-files value=\"" + name +
                                            ".rou.xml\"/>\n  </input>\n</configuration>\n");
  // As scenarios/CMakeLists.txt builds the static nets.
  run_tool({"netconvert", "--node-files", (dir / (name + ".nod.xml")).string(), "--edge-files",
            (dir / (name + ".edg.xml")).string(), "--output-file", (dir / (name + ".net.xml")).string(), "--precision",
            "6", "--offset.disable-normalization", "true", "--no-turnarounds", "true", "--no-warnings", "true",
            "--xml-validation", "never", "--verbose", "false"},
           dir / "netconvert.log", scenario_file(s) + ": building the generated net");
  s.sumocfg = dir / (name + ".sumocfg");
  s.ego = "ego";
  s.parameters = w.parameters;
  for (const GeneratedVehicle* v : vehicles) s.speed_profiles[v->id] = {{0.0, v->speed_mps}};
  if (!s.frames_set) s.frames = w.frames;
  if (s.panel_frames.empty())
    for (const int f : w.panel_frames)
      if (f >= 0 && f < s.frames && (s.panel_frames.empty() || s.panel_frames.back() != f)) s.panel_frames.push_back(f);
  return s;
}

GeneratedInputs::GeneratedInputs(const Scenario& scenario) : world_(plan_generated_world(scenario, scenario.tracker.grid)) {}

Scenario GeneratedInputs::write(const Scenario& scenario, const std::optional<fs::path>& dir) {
  if (!world_) return scenario;
  if (written_) throw std::logic_error("GeneratedInputs::write: the inputs are written once");
  written_ = true;
  if (dir) return with_generated_inputs(scenario, *world_, *dir);
  static std::atomic<int> counter{0};
  temporary_ = fs::temp_directory_path() / ("pgt-generated-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  fs::remove_all(temporary_);
  return with_generated_inputs(scenario, *world_, temporary_);  // a failure leaves the folder to the destructor
}

GeneratedInputs::~GeneratedInputs() {
  std::error_code ignored;
  if (!temporary_.empty()) fs::remove_all(temporary_, ignored);
}

}  // namespace pgt::eval
