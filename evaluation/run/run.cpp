#include "evaluation/run/run.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <set>
#include <sstream>


#include "evaluation/io/process.h"
#include "evaluation/report/metrics_json.h"
#include "evaluation/metrics/metrics.h"
#include "evaluation/report/panels.h"
#include "evaluation/sensor_cache/cache_store.h"
#include "evaluation/pipeline/pipeline.h"
#include "evaluation/scenario/scenario_generator.h"
#include "evaluation/sensor_cache/sensor_cache.h"
#include "evaluation/scenario/sumocfg_defaults.h"
#include "evaluation/report/report.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

// A fresh staging folder inside the output folder; removed on every exit path.
constexpr const char* kStagingPrefix = ".pgt-partial-";

// Staging folders of runs that died (killed, power lost): their pid no longer runs.
void remove_stale_staging(const fs::path& out) {
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(out, error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(kStagingPrefix, 0) != 0) continue;
    const std::string pid_text = name.substr(std::char_traits<char>::length(kStagingPrefix));
    if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::stol(pid_text);
    if (pid > 0 && pid != ::getpid() && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove_all(entry.path(), ignored);
    }
  }
}

// What an earlier run left in `out`: every file of the kinds a run writes (a shorter rerun must not
// keep an older run's speed_<id>.png beside its own), metrics.json first, so that from here on the
// folder does not look complete until the new metrics.json is moved in last.
void remove_previous_outputs(const fs::path& out) {
  std::error_code error;
  fs::remove(out / "metrics.json", error);
  for (const auto& entry : fs::directory_iterator(out, error)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    const bool plot = name.size() > 4 && name.compare(name.size() - 4, 4, ".png") == 0 &&
                      (name.rfind("speed_", 0) == 0 || name.rfind("orientation_", 0) == 0 ||
                       name.rfind("panel_", 0) == 0 || name == "timing.png" || name == "particles.png");
    if (plot || name == "frames.csv" || name == "tracks.csv" || name == "report.html" || name == "panels.mp4") fs::remove(entry.path(), error);
  }
}

class Staging {
 public:
  explicit Staging(const fs::path& out) : path_(out / (kStagingPrefix + std::to_string(::getpid()))) {
    remove_stale_staging(out);
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~Staging() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void check_writable(const fs::path& out) {
  if (auto problem = folder_problem(out)) throw ScenarioError("--out " + out.string() + ": " + *problem);
  std::error_code error;
  fs::create_directories(out, error);
  if (error) throw ScenarioError("--out " + out.string() + ": cannot create: " + error.message());
  const fs::path probe = out / (".pgt-write-test-" + std::to_string(::getpid()));
  {
    std::ofstream f(probe);
    if (!f) throw ScenarioError("--out " + out.string() + ": not writable");
  }
  fs::remove(probe, error);
}

// The output folder this run created, removed again (with the folders above it that it created)
// when the run ends before it wrote anything there: a run that fails at SUMO's load leaves nothing.
class CreatedOutput {
 public:
  explicit CreatedOutput(const fs::path& out) {
    fs::path p = fs::absolute(out).lexically_normal();
    if (!p.has_filename()) p = p.parent_path();
    std::error_code error;  // a path that cannot be looked at is check_writable's to report
    for (; !p.empty() && !fs::exists(p, error) && !error && p != p.parent_path(); p = p.parent_path()) created_.push_back(p);
  }
  ~CreatedOutput() {
    if (kept_) return;
    std::error_code ignored;
    for (const auto& p : created_)  // deepest first; stops at the first folder that is not empty
      if (!fs::remove(p, ignored)) break;
  }
  CreatedOutput(const CreatedOutput&) = delete;
  CreatedOutput& operator=(const CreatedOutput&) = delete;
  void keep() { kept_ = true; }

 private:
  std::vector<fs::path> created_;
  bool kept_ = false;
};

std::string format_duration(double seconds) {
  std::ostringstream s;
  const int total = static_cast<int>(std::lround(seconds));
  if (total >= 60) s << total / 60 << " min " << total % 60 << " s";
  else s << total << " s";
  return s.str();
}

}  // namespace

bool all_checks_pass(const RunRecord& record) {
  for (const auto& c : record.checks)
    if (c.unexpected_failure()) return false;
  return true;
}

fs::path sensor_cache_dir(const RunOptions& options) {
  if (options.cache_dir) return *options.cache_dir;
  if (const char* env = std::getenv("PGT_CACHE_DIR"); env && *env) return env;
  return fs::absolute(options.out).lexically_normal().parent_path() / ".pgt-cache";
}

RunRecord run_scenario(Scenario scenario, const RunOptions& options) {
  for (const auto& setting : options.sets) apply_override(scenario, setting);
  if (options.frames) scenario.frames = *options.frames, scenario.frames_set = true;
  const std::uint64_t seed = options.seed.value_or(static_cast<std::uint64_t>(scenario.sumo_seed));
  require_known_metrics(scenario.checks);
  resolve_sumocfg_defaults(scenario, seed, options.note);  // --ego auto, frames to the sumocfg's end
  StageConfigs configs = make_stage_configs(scenario, seed);
  // A generated scenario: its parameters checked before anything is written, its SUMO inputs kept
  // with the outputs (OUT/sumo/).
  GeneratedInputs generated(scenario);
  // SIGINT and SIGTERM end the run at the next frame or step, through the destructors below (the
  // staging folder .pgt-partial-<pid>, the folders this run created), never in the middle of a write.
  const InterruptGuard interrupt;
  CreatedOutput created(options.out);
  check_writable(options.out);
  Staging staging(options.out);
  if (generated.generated()) {
    scenario = generated.write(scenario, staging.path() / "sumo");
    configs = make_stage_configs(scenario, seed);
  }

  // The stages before the tracker: replayed from the sensor cache when it holds this key, else run
  // live (and recorded when the cache is on).
  std::unique_ptr<SensorSource> sensors;
  std::unique_ptr<SensorRecorder> recorder;
  std::unique_ptr<RecordingLock> replaying;  // the recording replayed stays whole while this run reads it
  const std::uint64_t cache_cap = options.cache ? cache_max_bytes() : 0;
  if (options.cache) {
    const fs::path cache = sensor_cache_dir(options);
    const SensorKeyInputs key_inputs = sensor_key_inputs(scenario, configs);
    const std::string key = sensor_key(key_inputs);
    const auto recording = find_recording(cache, key, scenario.frames);
    if (recording) replaying = RecordingLock::acquire(*recording);  // null: evicted since it was found
    if (replaying) {
      sensors = replay_sensors(*recording, configs, options.report);
      if (options.note) options.note("sensor cache: replaying " + key.substr(0, 12) + " from " + recording->string());
    } else {
      try {
        recorder = std::make_unique<SensorRecorder>(cache, key_inputs);
        if (options.note) options.note("sensor cache: recording " + key.substr(0, 12) + " into " + (cache / key).string());
      } catch (const std::exception& e) {  // a read-only cache still replays; this run goes without it
        if (options.note) options.note(std::string("sensor cache: not recording: ") + e.what());
      }
    }
  }
  // A recording that cannot be written is dropped; the run goes on.
  auto to_recorder = [&](auto&& write) {
    if (!recorder) return;
    try {
      write(*recorder);
    } catch (const std::exception& e) {
      if (options.note) options.note(std::string("sensor cache: recording dropped: ") + e.what());
      recorder.reset();
    }
  };
  Pipeline pipeline(configs, sensors ? std::move(sensors) : live_sensors(configs));
  MetricsAccumulator metrics(configs, scenario.name);
  const std::set<int> panel_frames(scenario.panel_frames.begin(), scenario.panel_frames.end());
  std::vector<fs::path> panels;
  const fs::path video_frames = staging.path() / "video_frames";
  const int video_every = options.report ? configs.evaluation.video_every : 0;
  if (video_every > 0) fs::create_directories(video_frames);
  int video_index = 0;

  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < scenario.frames; ++k) {
    throw_if_interrupted("the run's partial outputs were removed");
    const std::optional<FrameOutput> next = pipeline.step();
    if (!next) break;  // the world ended for the ego (it left, or was teleported): the metrics cover the frames run
    const FrameOutput& frame = *next;
    to_recorder([&](SensorRecorder& r) { r.add(frame); });
    metrics.add(frame);
    const bool panel = options.report && panel_frames.count(k);
    const bool video = video_every > 0 && k % video_every == 0;
    if (panel || video) {
      const cv::Mat image = make_panel({frame.left, frame.sensor.grid, frame.estimates, frame.objects.objects, frame.tracks,
                                        configs.camera, k, frame.frame.time_s});
      if (panel) {
        const fs::path file = staging.path() / ("panel_" + std::to_string(k) + ".png");
        write_image(file, image);
        panels.push_back(file.filename());
      }
      if (video) {
        char name[32];
        std::snprintf(name, sizeof name, "%05d.png", video_index++);
        const fs::path file = video_frames / name;
        write_image(file, image);
      }
    }
    if (options.progress) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double fps = (k + 1) / std::max(elapsed, 1e-9);
      std::ostringstream line;
      line << scenario.name << ": frame " << k + 1 << "/" << scenario.frames << ", " << std::fixed << std::setprecision(1)
           << fps << " frames/s, " << format_duration((scenario.frames - k - 1) / fps) << " left";
      options.progress(line.str());
    }
  }
  if (options.progress) options.progress("");
  const std::vector<sim::WorldEvent> events = pipeline.events();
  to_recorder([&](SensorRecorder& r) {
    // The cache's cap (cache_store.h): the least recently used recordings go; this one only when it
    // alone is beyond the cap.
    const fs::path recording = r.commit(events);
    auto evicted = trim_cache(sensor_cache_dir(options), cache_cap, recording);
    if (!evicted.empty() && evicted.front().folder.lexically_normal() == recording.lexically_normal()) {  // beyond the cap alone
      if (options.note)
        options.note("sensor cache: this run's recording (" + size_text(evicted.front().bytes) + ") is larger than the cap of " +
                     size_text(cache_cap) + " (PGT_CACHE_MAX_SIZE): not kept");
      evicted.erase(evicted.begin());
    }
    if (options.note && !evicted.empty()) {
      std::uint64_t bytes = 0;
      for (const auto& e : evicted) bytes += e.bytes;
      options.note("sensor cache: evicted " + std::to_string(evicted.size()) + " least recently used recording" +
                   (evicted.size() == 1 ? "" : "s") + " (" + size_text(bytes) + ") to stay under " + size_text(cache_cap) +
                   " (PGT_CACHE_MAX_SIZE)");
    }
  });

  RunRecord record = metrics.finish(scenario.checks);
  for (const auto& e : events) {
    if (e.end) record.warnings.push_back(e.text + " of the " + std::to_string(scenario.frames) + " asked; the metrics cover those");
    else record.warnings.push_back(e.text);
  }
  bool saw_actor = false;
  for (const auto& [id, series] : record.objects)
    for (const auto& f : series.frames) saw_actor = saw_actor || f.visible;
  if (!saw_actor) record.warnings.push_back(no_actor_warning(configs.simulation.ego_id, scenario.frames, scenario.ego_auto));
  if (options.note)
    for (const auto& w : record.warnings) options.note("warning: " + w);

  // Everything into the staging folder, then moved in; metrics.json last.
  write_frames_csv(record, staging.path() / "frames.csv");
  write_tracks_csv(record, staging.path() / "tracks.csv");
  std::vector<fs::path> outputs = {"frames.csv", "tracks.csv"};
  if (options.report) {
    std::optional<fs::path> video;
    if (video_index > 0) {
      write_video(video_frames / "%05d.png", staging.path() / "panels.mp4", 20.0 / video_every);
      video = "panels.mp4";
      outputs.push_back("panels.mp4");
    }
    fs::remove_all(video_frames);
    std::vector<fs::path> plots;
    for (const auto& p : write_plots(record, staging.path())) plots.push_back(p.filename());
    for (const auto& p : plots) outputs.push_back(p);
    for (const auto& p : panels) outputs.push_back(p);
    write_report_html(record, staging.path(), plots, panels, video);
    outputs.push_back("report.html");
  }
  write_metrics_json(record, staging.path() / "metrics.json");
  outputs.push_back("metrics.json");
  throw_if_interrupted("the run's partial outputs were removed");  // the last point before the folder changes
  remove_previous_outputs(options.out);  // metrics.json first: the folder is incomplete until its new one
  if (generated.generated()) {
    fs::remove_all(options.out / "sumo");
    fs::rename(staging.path() / "sumo", options.out / "sumo");
  }
  for (const auto& name : outputs) fs::rename(staging.path() / name, options.out / name);
  created.keep();
  return record;
}

std::string summary_table(const RunRecord& r) {
  std::ostringstream s;
  auto value = [&](const std::string& key) -> std::string {
    const auto it = r.metrics.find(key);
    if (it == r.metrics.end() || !std::isfinite(it->second)) return "-";
    std::ostringstream v;
    v << std::setprecision(4) << it->second;
    return v.str();
  };
  s << r.scenario << ": " << r.frames << " frames, seed " << r.seed << "\n";
  s << "  timing_ms   sim " << value("timing_ms.sim") << "  render " << value("timing_ms.render") << "  stereo "
    << value("timing_ms.stereo") << "  measurement " << value("timing_ms.measurement") << "  tracking "
    << value("timing_ms.tracking") << "  reconstruction " << value("timing_ms.reconstruction") << "  total "
    << value("timing_ms.total") << "\n";
  s << "  particles   mean " << value("particles.mean") << "  max " << value("particles.max") << "\n";
  s << "  grid        velocity_rmse_mps " << value("grid.velocity_rmse_mps") << "  dynamic_tpr "
    << value("grid.dynamic_tpr") << "  dynamic_fpr " << value("grid.dynamic_fpr") << "  nees_mean "
    << value("grid.nees_mean") << "\n";
  for (const auto& [id, series] : r.objects) {
    const std::string p = "objects." + id + ".";
    if (value(p + "frames_visible") == "0" || value(p + "frames_visible") == "-") continue;
    s << "  " << std::left << std::setw(12) << id << std::right << " visible " << value(p + "frames_visible")
      << "  lag " << value(p + "speed_lag_frames") << "  mae_kmh " << value(p + "speed_mae_kmh") << "  cuboid_mae_kmh "
      << value(p + "speed_mae_cuboid_kmh") << "  orient motion " << value(p + "orientation_motion_mean_deg") << " +- "
      << value(p + "orientation_motion_std_deg") << "  geometry " << value(p + "orientation_geometry_mean_deg")
      << " +- " << value(p + "orientation_geometry_std_deg") << "\n";
  }
  for (const auto& c : r.checks) {
    std::ostringstream bound;
    if (c.min) bound << ">= " << *c.min;
    if (c.min && c.max) bound << ", ";
    if (c.max) bound << "<= " << *c.max;
    std::ostringstream v;
    if (c.value) v << std::setprecision(4) << *c.value;
    else v << "-";
    std::string status = c.status();
    std::transform(status.begin(), status.end(), status.begin(), ::toupper);
    status.resize(6, ' ');
    s << "  check " << status << c.metric << " = " << v.str() << " (" << bound.str() << ")"
      << (c.expect_fail ? " expected to fail: " + *c.expect_fail : std::string()) << "\n";
  }
  return s.str();
}

}  // namespace pgt::eval
