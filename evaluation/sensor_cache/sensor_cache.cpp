#include "evaluation/sensor_cache/sensor_cache.h"

#include <signal.h>
#include <unistd.h>
#include <zlib.h>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <exception>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <stdexcept>
#include <type_traits>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "evaluation/io/json_numbers.h"
#include "evaluation/sensor_cache/sha256.h"
#include "evaluation/sensor_cache/stage_build.h"  // generated: PGT_SENSOR_STAGES_BUILD, PGT_VERSION
#include "sim/scenery.h"
#include "tracker/stereo/points.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

constexpr char kMagic[8] = {'P', 'G', 'T', 'S', 'F', '0', '0', '2'};
constexpr int kFormat = 2;  // 2: the truth section holds the images' body pitch

// --- Key text --------------------------------------------------------------------------------

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(std::numeric_limits<double>::max_digits10);
  s << v;
  return s.str();
}

// --- Binary values -----------------------------------------------------------------------------

class ByteWriter {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof value);
  }
  void put_text(const std::string& text) {
    put(static_cast<std::uint64_t>(text.size()));
    bytes_ += text;
  }
  void put_bytes(const void* data, std::size_t size) { bytes_.append(static_cast<const char*>(data), size); }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
};

class ByteReader {
 public:
  ByteReader(const char* data, std::size_t size) : p_(data), end_(data + size) {}
  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T value;
    std::memcpy(&value, take(sizeof value), sizeof value);
    return value;
  }
  std::string get_text() {
    const auto n = get<std::uint64_t>();
    return std::string(take(n), n);
  }
  const char* take(std::size_t n) {
    if (static_cast<std::size_t>(end_ - p_) < n) throw std::runtime_error("truncated");
    const char* at = p_;
    p_ += n;
    return at;
  }
  bool done() const { return p_ == end_; }

 private:
  const char* p_;
  const char* end_;
};

void put_pose(ByteWriter& w, const sim::Pose2& p) {
  w.put(p.x), w.put(p.y), w.put(p.heading_rad);
}
sim::Pose2 get_pose(ByteReader& r) {
  sim::Pose2 p;
  p.x = r.get<double>(), p.y = r.get<double>(), p.heading_rad = r.get<double>();
  return p;
}
void put_vector2(ByteWriter& w, const Eigen::Vector2d& v) { w.put(v.x()), w.put(v.y()); }
Eigen::Vector2d get_vector2(ByteReader& r) {
  const double x = r.get<double>();
  return {x, r.get<double>()};
}

// Every field of sim::Frame (sim/sim_types.h), the image size, the sensor's kind, the grid's
// geometry and the disparity's shape.
std::string truth_bytes(const SensorFrame& out) {
  ByteWriter w;
  const sim::Frame& f = out.frame;
  w.put(f.index), w.put(f.time_s);
  w.put_text(f.ego.id);
  put_pose(w, f.ego.rig), put_pose(w, f.ego.front);
  w.put(f.ego.speed_mps), w.put(f.ego.yaw_rate_rps), w.put(f.ego.length_m), w.put(f.ego.width_m), w.put(f.ego.height_m);
  w.put(f.odometry.speed_mps), w.put(f.odometry.yaw_rate_rps);
  w.put(static_cast<std::uint64_t>(f.actors.size()));
  for (const sim::Actor& a : f.actors) {
    w.put_text(a.id);
    w.put(a.key), w.put(static_cast<std::int32_t>(a.type));
    w.put_text(a.subtype);
    put_vector2(w, a.centre_world), w.put(a.heading_world_rad), put_vector2(w, a.velocity_world);
    put_vector2(w, a.centre_ego), w.put(a.heading_ego_rad), put_vector2(w, a.velocity_ego);
    w.put(a.speed_mps), w.put(a.length_m), w.put(a.width_m), w.put(a.height_m);
  }
  w.put(static_cast<std::uint64_t>(f.scenery_keys.size()));
  for (const int key : f.scenery_keys) w.put(key);
  w.put(out.timings.sim), w.put(out.timings.render), w.put(out.timings.stereo), w.put(out.timings.measurement);
  w.put(static_cast<std::int32_t>(out.images.width)), w.put(static_cast<std::int32_t>(out.images.height));
  w.put(out.images.body_pitch_deg);
  w.put(static_cast<std::int32_t>(out.sensor.sensor));
  const grid::GridGeometry& g = out.sensor.grid.geometry;
  w.put(g.rows), w.put(g.cols), w.put(g.cell_size_m), w.put(g.z_min_m), w.put(g.x_min_m);
  const cv::Mat& d = out.sensor.disparity;
  w.put(static_cast<std::int32_t>(d.rows)), w.put(static_cast<std::int32_t>(d.cols)), w.put(static_cast<std::int32_t>(d.type()));
  return w.bytes();
}

// --- Sections: [name length u8][name][codec u8][raw size u64][stored size u64][stored bytes] ---

enum class Codec : std::uint8_t { kZlib = 1, kPng = 2 };

// Raw deflate (no zlib header, no Adler-32: the frame's CRC-32 covers every byte), level 1:
// decoding speed is the same at every level, and recording stays cheap.
std::string deflate_bytes(const void* data, std::size_t size) {
  z_stream z{};
  if (deflateInit2(&z, Z_BEST_SPEED, Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("sensor cache: zlib cannot start");
  std::string out(deflateBound(&z, static_cast<uLong>(size)), '\0');
  z.next_in = static_cast<Bytef*>(const_cast<void*>(data));
  z.avail_in = static_cast<uInt>(size);
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(out.size());
  const int status = deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  if (status != Z_STREAM_END) throw std::runtime_error("sensor cache: zlib failed");
  return out;
}

void put_section(ByteWriter& w, const std::string& name, Codec codec, const void* data, std::size_t size) {
  const std::string stored = codec == Codec::kZlib ? deflate_bytes(data, size)
                                                   : std::string(static_cast<const char*>(data), size);  // already encoded
  w.put(static_cast<std::uint8_t>(name.size()));
  w.put_bytes(name.data(), name.size());
  w.put(static_cast<std::uint8_t>(codec));
  w.put(static_cast<std::uint64_t>(size));
  w.put(static_cast<std::uint64_t>(stored.size()));
  w.put_bytes(stored.data(), stored.size());
}

struct Section {
  Codec codec;
  std::uint64_t raw_size;
  const char* data;
  std::uint64_t size;
};

// Inflates a raw-deflate section into exactly `size` bytes at `into`.
void inflate_into(const Section& s, const std::string& name, void* into, std::size_t size) {
  if (s.codec != Codec::kZlib || s.raw_size != size) throw std::runtime_error("section " + name + " has the wrong size");
  z_stream z{};
  if (inflateInit2(&z, -15) != Z_OK) throw std::runtime_error("zlib cannot start");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(s.data));
  z.avail_in = static_cast<uInt>(s.size);
  z.next_out = static_cast<Bytef*>(into);
  z.avail_out = static_cast<uInt>(size);
  const int status = inflate(&z, Z_FINISH);
  const bool whole = status == Z_STREAM_END && z.total_out == size;
  inflateEnd(&z);
  if (!whole) throw std::runtime_error("section " + name + " does not inflate");
}

std::string hostname() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "host";
  std::string h(name);
  for (char& c : h)
    if (c == '-' || c == '/' || c == '.') c = '_';  // '-' separates the staging name's fields
  return h;
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  std::string bytes(static_cast<std::size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!in) throw std::runtime_error(file.string() + ": cannot read");
  return bytes;
}

void write_file(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

fs::path frame_file(const fs::path& recording, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%06d.bin", index);
  return recording / name;
}

// What a complete recording's manifest says: its frames, and what happened to the ego (a world
// that ended before the run's frames: the recording is the whole run, whatever frames are asked).
struct RecordingManifest {
  int frames = 0;
  std::vector<sim::WorldEvent> events;
  bool ended() const { return !events.empty() && events.back().end; }
};

// The manifest when `recording` is a complete recording of `key` (its manifest, written last,
// reads whole and names the key), else nullopt.
std::optional<RecordingManifest> read_manifest(const fs::path& recording, const std::string& key) {
  try {
    std::ifstream in(recording / "manifest.json");
    const nlohmann::json m = nlohmann::json::parse(in);
    if (whole_number<int>(m.at("format")) != kFormat || m.at("key").get<std::string>() != key) return std::nullopt;
    RecordingManifest out;
    out.frames = require_whole_number<int>(m.at("frames"), "frames");
    if (recording.filename().string() != "n" + std::to_string(out.frames)) return std::nullopt;
    for (const auto& e : m.value("events", nlohmann::json::array()))
      out.events.push_back(
          {require_whole_number<int>(e.at("frame"), "frame"), e.at("text").get<std::string>(), e.at("end").get<bool>()});
    return out;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<int> recorded_frames(const fs::path& recording, const std::string& key) {
  const auto manifest = read_manifest(recording, key);
  return manifest ? std::optional<int>(manifest->frames) : std::nullopt;
}

std::atomic<int> staging_counter{0};

// The stages before the tracker, replayed from a recording.
class ReplaySensors : public SensorSource {
 public:
  ReplaySensors(fs::path recording, const StageConfigs& configs, bool left_image)
      : recording_(std::move(recording)), camera_(configs.camera), stereo_(configs.stereo), seed_(configs.seed),
        left_image_(left_image) {
    // find_recording read it whole; a manifest gone since is a recording of no events.
    if (auto manifest = read_manifest(recording_, recording_.parent_path().filename().string())) manifest_ = *manifest;
  }

  const SensorFrame* next() override {
    if (manifest_.ended() && index_ >= manifest_.frames) {
      ended_ = true;
      return nullptr;
    }
    const fs::path file = frame_file(recording_, index_);
    try {
      decode_sensor_frame(read_file(file), left_image_, current_);
    } catch (const std::exception& e) {
      throw std::runtime_error("sensor cache: " + file.string() + ": " + e.what() + " (delete " +
                               recording_.string() + " to record it again)");
    }
    // Each frame carries its own index: a file copied or renamed over another is not replayed.
    if (current_.frame.index != index_)
      throw std::runtime_error("sensor cache: " + file.string() + ": holds frame " + std::to_string(current_.frame.index) +
                               ", not frame " + std::to_string(index_) + " (delete " + recording_.string() +
                               " to record it again)");
    // The points, as the front end makes them (tracker/stereo/front_end.cpp) from what it read.
    stereo::FrameResult& s = current_.sensor;
    if (s.sensor == stereo::Sensor::kIdeal) {
      const cv::Mat depth(current_.images.height, current_.images.width, CV_32FC1, current_.images.depth.data());
      s.points = stereo::points_from_depth(depth, camera_, stereo_.ideal_sigma_d_px, sensor_noise_seed(seed_, index_));
    } else {
      s.points = stereo::points_from_disparity(s.disparity, camera_, stereo_);
    }
    ++index_;
    return &current_;
  }

  std::vector<sim::WorldEvent> events() const override {
    std::vector<sim::WorldEvent> out;
    for (const auto& e : manifest_.events)
      if (e.end ? ended_ : e.frame < index_) out.push_back(e);
    return out;
  }

 private:
  RecordingManifest manifest_;
  bool ended_ = false;
  fs::path recording_;
  stereo::StereoCamera camera_;
  stereo::StereoConfig stereo_;
  std::uint64_t seed_;
  bool left_image_;
  SensorFrame current_;
  int index_ = 0;
};

}  // namespace

std::string stage_build() { return std::string(PGT_SENSOR_STAGES_BUILD) + " pgt " + PGT_VERSION; }

SensorKeyInputs sensor_key_inputs(const Scenario& scenario, const StageConfigs& c) {
  SensorKeyInputs in;
  in.build = stage_build();

  if (scenario.generator.empty()) {
    // Files by the name the sumocfg gives them, so a copied or moved scenario keeps its key.
    const fs::path base = c.simulation.sumocfg.parent_path();
    for (const fs::path& file : sumo_input_files(c.simulation.sumocfg))
      in.files.emplace_back(file.lexically_relative(base).string(), sha256_file(file));
  } else {
    // A generated world is its generator (whose code is in the build hash) and its resolved
    // parameters: the files it writes carry netconvert's date and would never match.
    in.files.emplace_back("generator", scenario.generator);
    for (const auto& [name, value] : scenario.parameters) in.files.emplace_back("param." + name, value);
  }

  auto& p = in.parameters;
  auto add = [&](const std::string& key, const std::string& value) { p.emplace_back(key, value); };
  auto num = [&](const std::string& key, double value) { add(key, number_text(value)); };

  // The world: SUMO and the odometry noise (sim::SimulationConfig, every field).
  const sim::SimulationConfig& s = c.simulation;
  add("world.seed", std::to_string(c.seed));  // also the ideal sensor's noise (sensor_noise_seed)
  add("sim.seed", std::to_string(s.seed));
  add("sim.sumocfg", s.sumocfg.filename().string());
  add("sim.ego", s.ego_id);
  num("sim.dt_s", s.dt_s);
  num("sim.odometry.speed_noise_mps", s.odometry.speed_noise_mps);
  num("sim.odometry.speed_bias_mps", s.odometry.speed_bias_mps);
  num("sim.odometry.yaw_rate_noise_rps", s.odometry.yaw_rate_noise_rps);
  num("sim.odometry.yaw_rate_bias_rps", s.odometry.yaw_rate_bias_rps);
  num("sim.odometry.speed_scale_error", s.odometry.speed_scale_error);
  num("sim.baseline_m", s.baseline_m);
  num("sim.range_of_interest_m", s.range_of_interest_m);
  num("sim.lane_change_s", s.lane_change_s);
  num("sim.max_wait_for_ego_s", s.max_wait_for_ego_s);
  for (std::size_t i = 0; i < s.static_obstacles.size(); ++i) {
    const sim::StaticObstacle& o = s.static_obstacles[i];
    add("sim.static_obstacle." + std::to_string(i), o.id + " " + o.type + " " + number_text(o.x) + " " + number_text(o.y) +
                                                        " " + number_text(o.heading_rad) + " " + number_text(o.length_m) +
                                                        " " + number_text(o.width_m) + " " + number_text(o.height_m));
  }
  for (const auto& [id, profile] : s.speed_profiles) {
    std::string knots;
    for (const auto& [t, v] : profile.knots) knots += number_text(t) + ":" + number_text(v) + " ";
    add("sim.speed_profile." + id, knots);
  }
  for (std::size_t i = 0; i < s.extra_sumo_options.size(); ++i)
    add("sim.extra_sumo_option." + std::to_string(i), s.extra_sumo_options[i]);

  // The renderer's rig.
  const render::CameraRig& r = c.rig;
  add("rig.size", std::to_string(r.width) + "x" + std::to_string(r.height));
  num("rig.focal_px", r.focal_px);
  num("rig.baseline_m", r.baseline_m);
  num("rig.height_m", r.height_m);
  num("rig.pitch_deg", r.pitch_deg);
  num("rig.cx", r.cx);
  num("rig.cy", r.cy);
  num("rig.far_m", r.far_m);
  num("rig.near_m", r.near_m);
  num("rig.right_rotation.pitch_deg", r.right_rotation.pitch_deg);
  num("rig.right_rotation.yaw_deg", r.right_rotation.yaw_deg);
  num("rig.right_rotation.roll_deg", r.right_rotation.roll_deg);
  // The camera faults (image noise, blur, vignetting, gains, right-camera rotation, body pitch):
  // every key of their table, so a fault added there is in the key without a line here.
  for (const auto& [key, value] : camera_fault_parameters().values(c.faults)) add(key, value);

  // The front end: its camera, its configuration (the stereo.* settings over the defaults, whose
  // code is in the build, plus what make_stage_configs sets) and the tracker's grid geometry.
  const stereo::StereoCamera& cam = c.camera;
  add("camera.size", std::to_string(cam.width) + "x" + std::to_string(cam.height));
  num("camera.focal_px", cam.focal_px);
  add("camera.cx", cam.cx ? number_text(*cam.cx) : "unset");
  add("camera.cy", cam.cy ? number_text(*cam.cy) : "unset");
  num("camera.baseline_m", cam.baseline_m);
  num("camera.height_m", cam.height_m);
  num("camera.pitch_deg", cam.pitch_deg);
  num("camera.max_range_m", cam.max_range_m);
  add("stereo.sensor (resolved)", stereo::to_string(c.stereo.sensor));
  add("stereo.road_ransac_seed (resolved)", std::to_string(c.stereo.road_ransac_seed));
  num("stereo.ideal_sigma_d_px (resolved)", c.stereo.ideal_sigma_d_px);
  for (const auto& [key, value] : stereo::stereo_parameters().values(c.stereo)) add(key, value);  // every stereo.* key
  const grid::GridGeometry& g = c.tracker.grid;
  add("grid.size", std::to_string(g.rows) + "x" + std::to_string(g.cols));
  num("grid.cell_size_m", g.cell_size_m);
  num("grid.z_min_m", g.z_min_m);
  num("grid.x_min_m", g.x_min_m);
  return in;
}

std::string sensor_key_text(const SensorKeyInputs& in) {
  std::string text = "build " + in.build + "\n";
  for (const auto& [name, hash] : in.files) text += "file " + name + " " + hash + "\n";
  for (const auto& [key, value] : in.parameters) text += "param " + key + " = " + value + "\n";
  return text;
}

std::string sensor_key(const SensorKeyInputs& in) { return sha256_hex(sensor_key_text(in)); }

std::string encode_sensor_frame(const SensorFrame& out) {
  const render::StereoFrame& im = out.images;
  const stereo::FrameResult& sensor = out.sensor;
  const auto pixels = static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height);
  if (im.left.size() != pixels || im.depth.size() != pixels || im.ids.size() != pixels)
    throw std::runtime_error("sensor cache: the frame's images do not match its size");
  ByteWriter w;
  w.put_bytes(kMagic, sizeof kMagic);
  const std::string truth = truth_bytes(out);
  put_section(w, "truth", Codec::kZlib, truth.data(), truth.size());
  std::vector<std::uint8_t> png;
  const cv::Mat left(im.height, im.width, CV_8UC1, const_cast<std::uint8_t*>(im.left.data()));
  if (!cv::imencode(".png", left, png, {cv::IMWRITE_PNG_COMPRESSION, 1}))
    throw std::runtime_error("sensor cache: cannot encode the left image");
  put_section(w, "left", Codec::kPng, png.data(), png.size());
  put_section(w, "depth", Codec::kZlib, im.depth.data(), pixels * sizeof(float));
  put_section(w, "ids", Codec::kZlib, im.ids.data(), pixels * sizeof(std::uint32_t));
  if (!sensor.disparity.empty()) {
    const cv::Mat d = sensor.disparity.isContinuous() ? sensor.disparity : sensor.disparity.clone();
    put_section(w, "disparity", Codec::kZlib, d.data, d.total() * d.elemSize());
  }
  put_section(w, "occupied", Codec::kZlib, sensor.grid.occupied.data(), sensor.grid.occupied.size());
  put_section(w, "in_view", Codec::kZlib, sensor.grid.in_view.data(), sensor.grid.in_view.size());
  const auto crc = static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(w.bytes().data()), static_cast<uInt>(w.bytes().size())));
  w.put(crc);
  return std::move(w.bytes());
}

void decode_sensor_frame(const std::string& bytes, bool left_image, SensorFrame& into) {
  if (bytes.size() < sizeof kMagic + sizeof(std::uint32_t) || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw std::runtime_error("not a sensor frame");
  const std::size_t body = bytes.size() - sizeof(std::uint32_t);
  std::uint32_t stored_crc;
  std::memcpy(&stored_crc, bytes.data() + body, sizeof stored_crc);
  if (static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(body))) != stored_crc)
    throw std::runtime_error("CRC mismatch");

  std::map<std::string, Section> sections;
  ByteReader r(bytes.data() + sizeof kMagic, body - sizeof kMagic);
  while (!r.done()) {
    const auto name_size = r.get<std::uint8_t>();
    const std::string name(r.take(name_size), name_size);
    Section s;
    s.codec = static_cast<Codec>(r.get<std::uint8_t>());
    s.raw_size = r.get<std::uint64_t>();
    s.size = r.get<std::uint64_t>();
    s.data = r.take(s.size);
    sections[name] = s;
  }
  auto section = [&](const std::string& name) -> const Section& {
    const auto it = sections.find(name);
    if (it == sections.end()) throw std::runtime_error("no " + name + " section");
    return it->second;
  };

  std::string truth(section("truth").raw_size, '\0');
  inflate_into(section("truth"), "truth", truth.data(), truth.size());
  ByteReader t(truth.data(), truth.size());
  sim::Frame& f = into.frame;
  f.index = t.get<int>();
  f.time_s = t.get<double>();
  f.ego.id = t.get_text();
  f.ego.rig = get_pose(t);
  f.ego.front = get_pose(t);
  f.ego.speed_mps = t.get<double>(), f.ego.yaw_rate_rps = t.get<double>();
  f.ego.length_m = t.get<double>(), f.ego.width_m = t.get<double>(), f.ego.height_m = t.get<double>();
  f.odometry.speed_mps = t.get<double>(), f.odometry.yaw_rate_rps = t.get<double>();
  f.actors.resize(t.get<std::uint64_t>());
  for (sim::Actor& a : f.actors) {
    a.id = t.get_text();
    a.key = t.get<int>();
    a.type = static_cast<sim::ActorType>(t.get<std::int32_t>());
    a.subtype = t.get_text();
    a.centre_world = get_vector2(t), a.heading_world_rad = t.get<double>(), a.velocity_world = get_vector2(t);
    a.centre_ego = get_vector2(t), a.heading_ego_rad = t.get<double>(), a.velocity_ego = get_vector2(t);
    a.speed_mps = t.get<double>(), a.length_m = t.get<double>(), a.width_m = t.get<double>(), a.height_m = t.get<double>();
  }
  f.scenery_keys.resize(t.get<std::uint64_t>());
  for (int& key : f.scenery_keys) key = t.get<int>();
  StageTimings& timings = into.timings;
  timings = {};
  timings.sim = t.get<double>(), timings.render = t.get<double>(), timings.stereo = t.get<double>();
  timings.measurement = t.get<double>();
  render::StereoFrame& im = into.images;
  im.width = t.get<std::int32_t>(), im.height = t.get<std::int32_t>();
  im.body_pitch_deg = t.get<double>();
  stereo::FrameResult& sensor = into.sensor;
  sensor = stereo::FrameResult();
  sensor.sensor = static_cast<stereo::Sensor>(t.get<std::int32_t>());
  grid::GridGeometry g;
  g.rows = t.get<int>(), g.cols = t.get<int>();
  g.cell_size_m = t.get<double>(), g.z_min_m = t.get<double>(), g.x_min_m = t.get<double>();
  const int disparity_rows = t.get<std::int32_t>(), disparity_cols = t.get<std::int32_t>();
  const int disparity_type = t.get<std::int32_t>();
  if (!t.done()) throw std::runtime_error("truth section too long");

  const auto pixels = static_cast<std::size_t>(im.width) * static_cast<std::size_t>(im.height);
  im.right.clear();
  im.left.clear();
  if (left_image) {
    const Section& s = section("left");
    const cv::Mat png(1, static_cast<int>(s.size), CV_8UC1, const_cast<char*>(s.data));
    const cv::Mat left = cv::imdecode(png, cv::IMREAD_UNCHANGED);
    if (left.type() != CV_8UC1 || left.cols != im.width || left.rows != im.height || !left.isContinuous())
      throw std::runtime_error("the left image does not decode");
    im.left.assign(left.data, left.data + pixels);
  }
  im.depth.resize(pixels);
  inflate_into(section("depth"), "depth", im.depth.data(), pixels * sizeof(float));
  im.ids.resize(pixels);
  inflate_into(section("ids"), "ids", im.ids.data(), pixels * sizeof(std::uint32_t));
  if (disparity_rows > 0) {
    sensor.disparity.create(disparity_rows, disparity_cols, disparity_type);
    inflate_into(section("disparity"), "disparity", sensor.disparity.data,
                 sensor.disparity.total() * sensor.disparity.elemSize());
  }
  sensor.grid = grid::MeasurementGrid(g);
  inflate_into(section("occupied"), "occupied", sensor.grid.occupied.data(), sensor.grid.occupied.size());
  sensor.grid.in_view.resize(section("in_view").raw_size);
  if (!sensor.grid.in_view.empty())
    inflate_into(section("in_view"), "in_view", sensor.grid.in_view.data(), sensor.grid.in_view.size());
}

std::optional<fs::path> find_recording(const fs::path& cache, const std::string& key, int frames) {
  std::optional<fs::path> best;
  int best_frames = 0;
  std::error_code error;
  for (fs::directory_iterator it(cache / key, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.size() < 2 || name[0] != 'n') continue;
    const auto manifest = read_manifest(it->path(), key);
    if (!manifest) continue;
    const int n = manifest->frames;
    // A world that ended after n frames is the whole run for any request of n frames or more.
    if ((n < frames && !manifest->ended()) || (best && n >= best_frames)) continue;
    bool whole = true;  // every frame file there (each checks its own CRC when read)
    for (int k = 0; k < std::min(frames, n) && whole; ++k) whole = fs::is_regular_file(frame_file(it->path(), k), error);
    if (!whole) continue;
    best = it->path();
    best_frames = n;
  }
  return best;
}

// The recorder's thread: encodes and writes the frames add() queued, in order.
struct SensorRecorder::Writer {
  struct Frame {
    SensorFrame data;  // an owned copy of what encode_sensor_frame reads
    fs::path file;
  };
  static constexpr std::size_t kQueued = 3;  // frames waiting at most (each about 3.5 MB)

  Writer() : thread([this] { run(); }) {}
  ~Writer() { finish(); }

  void push(std::unique_ptr<Frame> frame) {
    std::unique_lock<std::mutex> lock(mutex);
    changed.wait(lock, [&] { return queue.size() < kQueued || error; });
    if (error) std::rethrow_exception(error);
    queue.push_back(std::move(frame));
    changed.notify_all();
  }
  // Waits until every queued frame is written; rethrows the first error.
  std::uint64_t finish() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      closing = true;
      changed.notify_all();
    }
    if (thread.joinable()) thread.join();
    if (error) std::rethrow_exception(error);
    return bytes;
  }

  void run() {
    for (;;) {
      std::unique_ptr<Frame> frame;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return !queue.empty() || closing; });
        if (queue.empty()) return;
        frame = std::move(queue.front());
        queue.pop_front();
        changed.notify_all();
      }
      try {
        const std::string encoded = encode_sensor_frame(frame->data);
        write_file(frame->file, encoded);
        bytes += encoded.size();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        error = std::current_exception();
        queue.clear();
        changed.notify_all();
        return;
      }
    }
  }

  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::unique_ptr<Frame>> queue;
  bool closing = false;
  std::exception_ptr error;
  std::uint64_t bytes = 0;
  std::thread thread;  // last: starts once the rest is constructed
};

SensorRecorder::SensorRecorder(const fs::path& cache, const SensorKeyInputs& inputs)
    : cache_(cache), key_(sensor_key(inputs)), key_text_(sensor_key_text(inputs)) {
  const fs::path folder = cache_ / key_;
  std::error_code error;
  fs::create_directories(folder, error);
  if (error) throw std::runtime_error("--cache " + cache_.string() + ": cannot create " + folder.string() + ": " + error.message());
  // Staging folders of this host's runs that died (killed, or a fault) hold nothing usable.
  const std::string host = hostname();
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    const std::string prefix = ".staging-" + host + "-";
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
  staging_ = folder / (".staging-" + host + "-" + std::to_string(::getpid()) + "-" + std::to_string(staging_counter++));
  fs::remove_all(staging_, error);
  fs::create_directories(staging_, error);
  if (error) throw std::runtime_error("--cache " + cache_.string() + ": cannot write " + staging_.string() + ": " + error.message());
  write_file(staging_ / "key.txt", key_text_);
  writer_ = std::make_unique<Writer>();
}

SensorRecorder::~SensorRecorder() {
  if (writer_) {
    try {
      writer_->finish();
    } catch (const std::exception&) {  // the run failed already, or the recording is dropped
    }
  }
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void SensorRecorder::add(const FrameOutput& frame) {
  auto copy = std::make_unique<Writer::Frame>();
  SensorFrame& d = copy->data;
  d.frame = frame.frame;
  d.images.width = frame.images.width;
  d.images.height = frame.images.height;
  d.images.body_pitch_deg = frame.images.body_pitch_deg;
  d.images.left = frame.images.left;
  d.images.depth = frame.images.depth;
  d.images.ids = frame.images.ids;
  d.sensor.sensor = frame.sensor.sensor;
  d.sensor.grid = frame.sensor.grid;
  d.sensor.disparity = frame.sensor.disparity.clone();
  d.timings = frame.timings;
  copy->file = frame_file(staging_, frames_);
  writer_->push(std::move(copy));
  ++frames_;
}

fs::path SensorRecorder::commit(const std::vector<sim::WorldEvent>& events) {
  const std::uint64_t bytes = writer_->finish();
  nlohmann::json m = {{"format", kFormat}, {"key", key_}, {"frames", frames_}, {"bytes", bytes}, {"pgt", PGT_VERSION}};
  m["events"] = nlohmann::json::array();
  for (const auto& e : events) m["events"].push_back({{"frame", e.frame}, {"text", e.text}, {"end", e.end}});
  write_file(staging_ / "manifest.json", m.dump(2) + "\n");  // last: from here on the folder is complete
  const fs::path target = cache_ / key_ / ("n" + std::to_string(frames_));
  committed_ = true;
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (::rename(staging_.c_str(), target.c_str()) == 0) return target;
    if (errno != EEXIST && errno != ENOTEMPTY) break;
    if (recorded_frames(target, key_) == frames_) break;  // another run was first: keep its recording
    // A folder without a whole manifest at the target is not a recording (never renamed in like
    // that): move it aside and take its place.
    const fs::path broken = cache_ / key_ / (".broken-" + hostname() + "-" + std::to_string(::getpid()) + "-" +
                                             std::to_string(staging_counter++));
    if (::rename(target.c_str(), broken.c_str()) == 0) {
      std::error_code ignored;
      fs::remove_all(broken, ignored);
    }
  }
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
  if (recorded_frames(target, key_) != frames_) throw std::runtime_error("sensor cache: cannot move " + staging_.string() + " to " + target.string());
  return target;
}

std::unique_ptr<SensorSource> replay_sensors(const fs::path& recording, const StageConfigs& configs, bool left_image) {
  return std::make_unique<ReplaySensors>(recording, configs, left_image);
}

}  // namespace pgt::eval
