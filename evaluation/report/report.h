#pragma once
// What a user of `pgt run` reads (docs/outputs.md): frames.csv, the gnuplot plots (paper Fig. 11,
// 12 and 16, plus timings and particle counts), the panel video and the self-contained
// report.html. metrics.json is in metrics_json.h, the panels (Fig. 10) in panels.h.
// Every writer goes through a temporary file and a rename, so an interrupted run never leaves
// a file that looks complete; errors are std::runtime_error naming the file or the tool.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/io/text_tools.h"  // write_text_file
#include "evaluation/metrics/run_record.h"

namespace pgt::eval {

// frames.csv: one row per frame and object (frames in order, objects by id), columns
//   frame,time_s,id,type,visible,truth_cells,x_m,z_m,truth_speed_kmh,truth_speed_mps,
//   truth_orientation_deg,grid_speed_kmh,grid_speed_mps,grid_orientation_deg,cuboid_speed_kmh,
//   cuboid_speed_mps,motion_orientation_deg,geometry_orientation_deg,ego_speed_kmh
// Absent estimates are empty cells; ids with commas or quotes are quoted (RFC 4180).
std::string frames_csv_text(const RunRecord& record);
void write_frames_csv(const RunRecord& record, const std::filesystem::path& file);

// tracks.csv: one row per frame and reported object track (frames in order, tracks by id), columns
//   frame,time_s,track_id,status,truth_id,x_m,z_m,vx_mps,vz_mps,speed_kmh,speed_sigma_kmh,
//   orientation_deg,length_m,width_m,age,hits,moving
// status: confirmed | coasting; truth_id: the actor matched to it (empty: a false track).
std::string tracks_csv_text(const RunRecord& record);
void write_tracks_csv(const RunRecord& record, const std::filesystem::path& file);

// A file-name-safe form of an object id: [A-Za-z0-9_-] kept, anything else becomes '_'.
std::string sanitize_id(const std::string& id);

// Objects visible in fewer frames get no plots.
inline constexpr int kMinPlotFrames = 10;

// PNG plots with gnuplot, into `dir` (created if needed); returns the files written in this
// order: speed_<id>.png for every object visible in >= kMinPlotFrames frames (truth, grid and
// cuboid estimates and the ego speed in km/h versus time: Fig. 11/12), orientation_<id>.png for
// every such object with a motion-based orientation in any frame (motion-based, geometry-based
// and truth in degrees versus frame: Fig. 16), timing.png (stacked stage times per frame, ms)
// and particles.png (particles per frame). Ids are sanitized; colliding names get _2, _3...
// gnuplot's script and data files live in `dir` only while it runs. Throws std::runtime_error
// when gnuplot is missing or fails (its error text included).
std::vector<std::filesystem::path> write_plots(const RunRecord& record, const std::filesystem::path& dir);

// report.html in `dir`: scenario, settings, the check table, per-object metrics, grid,
// measurement, timing and particle metrics, the plots and a strip of panels (PNG files
// embedded as base64 data URIs) and the video (linked by its path relative to `dir`, since it
// is large). Relative paths in plots, panels and video are taken relative to `dir`. Returns
// the page's path.
std::filesystem::path write_report_html(const RunRecord& record, const std::filesystem::path& dir,
                                        const std::vector<std::filesystem::path>& plots,
                                        const std::vector<std::filesystem::path>& panels,
                                        const std::optional<std::filesystem::path>& video);

// H.264 mp4 (yuv420p, odd sizes padded to even) with ffmpeg from numbered images:
// `frame_pattern` is printf-style, e.g. DIR/%05d.png, numbered from `start_number`. Returns
// out_mp4. Throws std::runtime_error when ffmpeg is missing or fails (its error text included).
std::filesystem::path write_video(const std::filesystem::path& frame_pattern, const std::filesystem::path& out_mp4,
                                  double fps, int start_number = 0);

}  // namespace pgt::eval
