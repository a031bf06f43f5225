#pragma once
// Sensor replay (docs/regression.md, "Sensor replay"): everything before the tracker (SUMO, rendering, stereo, elevation
// map, the raw measurement grid, and what the metrics, the reconstruction and the panels read of
// it) is recorded once per key and replayed when the key matches.
//
// The key is the SHA-256 of a canonical text of its inputs: the build of the pre-tracker stages'
// code, the contents of the SUMO files, and every parameter those stages take (world seed, camera,
// odometry, sim, the camera faults (camera_faults.h), stereo.*, sensor, dt and the tracker's grid
// geometry). Tracker parameters other than the grid geometry, reconstruction.*, evaluation.* and the
// frame count are not in it.
//
// Layout: <cache>/<key>/n<frames>/ holds one recording: frame_000000.bin ... (each frame
// compressed losslessly, a CRC-32 at its end), key.txt (the key's inputs, for people) and
// manifest.json, written last. A recording is written into <cache>/<key>/.staging-<host>-<pid>-<n>
// and renamed into place when complete, so a killed run leaves nothing that looks complete, and
// two runs recording the same key never write into each other's folder: the first rename wins.
// A recording of N frames serves every run of N frames or fewer.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "evaluation/sensor_cache/input_digest.h"  // sumo_input_files: the files in the key
#include "evaluation/pipeline/pipeline.h"
#include "evaluation/scenario/scenario.h"

namespace pgt::eval {

// What a key is made of, as plain data (tests change each part alone).
struct SensorKeyInputs {
  std::string build;                                            // stage_build()
  std::vector<std::pair<std::string, std::string>> files;       // SUMO file (as the sumocfg names it) -> SHA-256
  std::vector<std::pair<std::string, std::string>> parameters;  // key -> value text, full precision
};

// The pre-tracker stages' code: a SHA-256 of the sources of sim/, render/, tracker/stereo/,
// evaluation/scenario/, evaluation/pipeline/, evaluation/sensor_cache/ and the grid headers they use, the compiler, its flags and the OpenCV,
// SUMO and OSMesa versions, computed at build time; with the pgt version.
std::string stage_build();

// The inputs of the key for a run of `scenario` with these configurations (from make_stage_configs).
// Throws std::runtime_error when a SUMO file cannot be read.
SensorKeyInputs sensor_key_inputs(const Scenario& scenario, const StageConfigs& configs);

std::string sensor_key_text(const SensorKeyInputs& inputs);  // one "name value" line each
std::string sensor_key(const SensorKeyInputs& inputs);       // 64 hex digits

// One frame as bytes and back, lossless: the left image as PNG, depth, ids, disparity and the
// measurement grid zlib-compressed, the truth and timings as binary values; a CRC-32 at the end.
// decode_sensor_frame throws std::runtime_error on corrupt bytes; with left_image false the left
// image is not decoded (it stays empty) and nothing else is lost.
std::string encode_sensor_frame(const SensorFrame& frame);
void decode_sensor_frame(const std::string& bytes, bool left_image, SensorFrame& into);

// A complete recording of `key` with at least `frames` frames (the shortest such), or one whose
// world ended before (it is the whole run), or nullopt.
std::optional<std::filesystem::path> find_recording(const std::filesystem::path& cache, const std::string& key,
                                                    int frames);

// Writes one recording, frame by frame, into a staging folder of the cache. Frames are copied
// by add() and compressed and written by a thread of the recorder's own, beside the pipeline.
class SensorRecorder {
 public:
  // Creates the staging folder (and removes this host's staging folders of runs that died).
  // Throws std::runtime_error when the cache folder cannot be written.
  SensorRecorder(const std::filesystem::path& cache, const SensorKeyInputs& inputs);
  ~SensorRecorder();  // removes the staging folder unless committed
  SensorRecorder(const SensorRecorder&) = delete;
  SensorRecorder& operator=(const SensorRecorder&) = delete;

  // Throws std::runtime_error when an earlier frame could not be written.
  void add(const FrameOutput& frame);
  // Waits for the frames, writes manifest.json (with the world's events: a recording whose world
  // ended is the whole run for any number of frames from there) and renames the folder into place;
  // when another run got there first, its recording stays and ours is dropped. Returns the
  // recording's folder.
  std::filesystem::path commit(const std::vector<sim::WorldEvent>& events = {});

  const std::string& key() const { return key_; }

 private:
  struct Writer;
  std::filesystem::path cache_, staging_;
  std::string key_, key_text_;
  int frames_ = 0;
  bool committed_ = false;
  std::unique_ptr<Writer> writer_;
};

// Replays a recording: frame k on the k-th call, the points reprojected from the recorded
// disparity (or depth, for the ideal sensor) by the front end's own functions. Throws
// std::runtime_error on a missing or corrupt frame, naming the file.
std::unique_ptr<SensorSource> replay_sensors(const std::filesystem::path& recording, const StageConfigs& configs,
                                             bool left_image);

}  // namespace pgt::eval
