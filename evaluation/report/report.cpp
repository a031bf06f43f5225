#include "evaluation/report/report.h"

#include "evaluation/io/html_page.h"
#include "evaluation/io/process.h"
#include "evaluation/io/text_tools.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>

namespace pgt::eval {
namespace fs = std::filesystem;
namespace {

constexpr double kKmhPerMps = 3.6;

// --- Small text helpers ---------------------------------------------------------------------


// Fixed 6 decimals for CSV numbers (stable across runs, exact enough for m/s and degrees).
std::string csv_number(double value) { return std::isfinite(value) ? format("%.6f", value) : std::string(); }
std::string csv_optional(const std::optional<double>& value, double scale = 1.0) {
  return value ? csv_number(*value * scale) : std::string();
}

// Numbers in gnuplot data files: NaN where there is no value (gnuplot skips those points).
std::string dat_number(double value) { return std::isfinite(value) ? format("%.6g", value) : std::string("NaN"); }
std::string dat_optional(const std::optional<double>& value, double scale = 1.0) {
  return value ? dat_number(*value * scale) : std::string("NaN");
}

// A gnuplot single-quoted string ('' is a quote inside one).

// A POSIX shell single-quoted word.




// --- External tools ---------------------------------------------------------------------------

// Removes the listed files when it goes out of scope (temporary scripts, data, logs).

// Runs `command` (a shell line whose stderr goes to `log`) and throws naming `tool` when it
// cannot be started or fails; the first lines of its error output are part of the message.

// The cairo terminal draws antialiased text and lines; the libgd one is the fallback. Probed on
// every call (one short gnuplot start) so that a PATH change is never answered from a cache.

// --- Plots ------------------------------------------------------------------------------------

// Degrees of `angle` shifted by whole periods to lie nearest `reference`.
double nearest_equivalent(double angle, double reference, double period) {
  return reference + std::remainder(angle - reference, period);
}

std::optional<double> metric(const RunRecord& record, const std::string& key) {
  const auto it = record.metrics.find(key);
  if (it == record.metrics.end() || !std::isfinite(it->second)) return std::nullopt;
  return it->second;
}

// One figure: its data file, the gnuplot commands that draw it and the final PNG.
struct Figure {
  fs::path png;
  std::string data, commands;
};

std::string speed_title(const RunRecord& record, const ObjectSeries& s) {
  std::string title = s.id + " (" + s.type + "): speed";
  const std::string prefix = "objects." + s.id + ".";
  if (const auto mae = metric(record, prefix + "speed_mae_kmh")) title += format(", MAE %.2f km/h", *mae);
  if (const auto lag = metric(record, prefix + "speed_lag_frames")) title += format(" after a lag of %.0f frames", *lag);
  if (const auto mae = metric(record, prefix + "track.speed_mae_kmh")) title += format("; track %.2f km/h", *mae);
  if (const auto lag = metric(record, prefix + "track.speed_lag_frames")) title += format(", lag %.0f", *lag);
  return title;
}

Figure speed_figure(const RunRecord& record, const ObjectSeries& s, const std::map<int, const FrameSummary*>& frames) {
  Figure f;
  std::ostringstream data;
  data << "# time_s truth_kmh grid_kmh cuboid_kmh ego_kmh track_kmh\n";
  for (const ObjectFrame& o : s.frames) {
    const auto summary = frames.find(o.frame);
    const double ego = summary != frames.end() ? summary->second->ego_speed_mps * kKmhPerMps : NAN;
    data << dat_number(o.time_s) << ' ' << dat_number(o.truth_speed_mps * kKmhPerMps) << ' '
         << (o.visible ? dat_optional(o.grid_speed_mps, kKmhPerMps) : "NaN") << ' '
         << (o.visible ? dat_optional(o.cuboid_speed_mps, kKmhPerMps) : "NaN") << ' ' << dat_number(ego) << ' '
         << dat_optional(o.track_speed_mps, kKmhPerMps) << '\n';
  }
  f.data = data.str();
  std::ostringstream gp;
  gp << "set title " << gp_quote(speed_title(record, s)) << "\n"
     << "set xlabel 'time (s)'\nset ylabel 'speed (km/h)'\nset yrange [0:*]\n"
     << "plot DATA using 1:5 with lines lw 2 lc rgb '#1f5fbf' title 'ego speed', \\\n"
     << "     DATA using 1:2 with lines lw 2 dt 2 lc rgb '#222222' title 'truth', \\\n"
     << "     DATA using 1:3 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#2ca02c' title 'grid cells estimate', \\\n"
     << "     DATA using 1:4 with points pt 6 ps 0.6 lc rgb '#d62728' title 'cuboid estimate', \\\n"
     << "     DATA using 1:6 with linespoints lw 1.5 pt 5 ps 0.4 lc rgb '#9467bd' title 'object track'\n";
  f.commands = gp.str();
  return f;
}

Figure orientation_figure(const RunRecord& record, const ObjectSeries& s) {
  Figure f;
  std::ostringstream data;
  data << "# frame truth_deg motion_deg geometry_deg track_deg (unwrapped: nearest to the unwrapped truth)\n";
  std::optional<double> truth;  // unwrapped across frames so a path through 0/360 stays continuous
  for (const ObjectFrame& o : s.frames) {
    truth = truth ? nearest_equivalent(o.truth_orientation_deg, *truth, 360.0) : o.truth_orientation_deg;
    const double motion = o.visible && o.motion_orientation_deg
                              ? nearest_equivalent(*o.motion_orientation_deg, *truth, 360.0) : NAN;
    // Geometry has a 180° ambiguity (docs/architecture.md, frames): shown as the nearer of θ and θ + 180°.
    const double geometry = o.visible && o.geometry_orientation_deg
                                ? nearest_equivalent(*o.geometry_orientation_deg, *truth, 180.0) : NAN;
    const double track = o.track_orientation_deg ? nearest_equivalent(*o.track_orientation_deg, *truth, 360.0) : NAN;
    data << o.frame << ' ' << dat_number(*truth) << ' ' << dat_number(motion) << ' ' << dat_number(geometry) << ' '
         << dat_number(track) << '\n';
  }
  f.data = data.str();
  std::string title = s.id + " (" + s.type + "): orientation";
  const std::string prefix = "objects." + s.id + ".";
  const auto mm = metric(record, prefix + "orientation_motion_mean_deg");
  const auto ms = metric(record, prefix + "orientation_motion_std_deg");
  const auto gm = metric(record, prefix + "orientation_geometry_mean_deg");
  const auto gs = metric(record, prefix + "orientation_geometry_std_deg");
  if (mm && ms) title += format(", motion %.2f", *mm) + format(" ± %.2f°", *ms);
  if (gm && gs) title += format(", geometry %.2f", *gm) + format(" ± %.2f°", *gs);
  if (const auto mae = metric(record, prefix + "track.orientation_mae_deg")) title += format("; track MAE %.2f°", *mae);
  std::ostringstream gp;
  gp << "set title " << gp_quote(title) << "\n"
     << "set xlabel 'frame'\nset ylabel 'orientation (degrees)'\nset yrange [*:*]\n"
     << "plot DATA using 1:2 with lines lw 2 dt 2 lc rgb '#222222' title 'truth', \\\n"
     << "     DATA using 1:4 with linespoints lw 1 pt 6 ps 0.5 lc rgb '#1f5fbf' title 'geometry-based (mod 180)', \\\n"
     << "     DATA using 1:3 with linespoints lw 1.5 pt 7 ps 0.4 lc rgb '#2ca02c' title 'motion-based', \\\n"
     << "     DATA using 1:5 with linespoints lw 1.5 pt 5 ps 0.4 lc rgb '#9467bd' title 'object track'\n";
  f.commands = gp.str();
  return f;
}

Figure timing_figure(const RunRecord& record) {
  Figure f;
  std::ostringstream data;
  data << "# frame cumulative: sim render stereo measurement tracking reconstruction; total (ms)\n";
  for (const FrameSummary& s : record.frame_summaries) {
    double c = 0;
    data << s.frame;
    for (const double stage : {s.sim_ms, s.render_ms, s.stereo_ms, s.measurement_ms, s.tracking_ms, s.reconstruction_ms}) {
      c += stage;
      data << ' ' << dat_number(c);
    }
    data << ' ' << dat_number(s.total_ms) << '\n';
  }
  f.data = data.str();
  std::string title = record.scenario + ": time per frame by stage (stacked)";
  if (const auto total = metric(record, "timing_ms.total")) title += format(", median total %.1f ms", *total);
  std::ostringstream gp;
  gp << "set title " << gp_quote(title) << "\n"
     << "set xlabel 'frame'\nset ylabel 'time (ms)'\nset yrange [0:*]\nset style fill solid 0.75 noborder\n"
     << "plot DATA using 1:(0):2 with filledcurves lc rgb '#8c564b' title 'sim', \\\n"
     << "     DATA using 1:2:3 with filledcurves lc rgb '#9467bd' title 'render', \\\n"
     << "     DATA using 1:3:4 with filledcurves lc rgb '#1f77b4' title 'stereo', \\\n"
     << "     DATA using 1:4:5 with filledcurves lc rgb '#17becf' title 'measurement', \\\n"
     << "     DATA using 1:5:6 with filledcurves lc rgb '#2ca02c' title 'tracking', \\\n"
     << "     DATA using 1:6:7 with filledcurves lc rgb '#ff7f0e' title 'reconstruction', \\\n"
     << "     DATA using 1:8 with lines lw 1.5 lc rgb '#000000' title 'total'\n";
  f.commands = gp.str();
  return f;
}

Figure particles_figure(const RunRecord& record) {
  Figure f;
  std::ostringstream data;
  data << "# frame particles\n";
  for (const FrameSummary& s : record.frame_summaries) data << s.frame << ' ' << s.particles << '\n';
  f.data = data.str();
  std::string title = record.scenario + ": particles per frame";
  if (const auto mean = metric(record, "particles.mean")) title += format(", mean %.0f", *mean);
  if (const auto max = metric(record, "particles.max")) title += format(", max %.0f", *max);
  std::ostringstream gp;
  gp << "set title " << gp_quote(title) << "\n"
     << "set xlabel 'frame'\nset ylabel 'particles'\nset yrange [0:*]\nset format y '%.0f'\n"
     << "plot DATA using 1:2 with lines lw 2 lc rgb '#1f5fbf' title 'particles'\n";
  f.commands = gp.str();
  return f;
}

int visible_frames(const ObjectSeries& s) {
  return static_cast<int>(std::count_if(s.frames.begin(), s.frames.end(), [](const ObjectFrame& o) { return o.visible; }));
}

// --- HTML -------------------------------------------------------------------------------------

constexpr const char* kCss = R"(
body { margin: 0; }
header { background: #1d2a3a; color: #fff; padding: 18px 32px; }
header h1 { margin: 0 0 4px 0; font-size: 22px; }
header .meta { color: #c8d2de; font-size: 14px; }
main { padding: 8px 32px 40px 32px; max-width: 1400px; }
h2 { font-size: 18px; margin: 28px 0 10px 0; border-bottom: 1px solid #d5d9df; padding-bottom: 4px; }
table { box-shadow: 0 1px 2px rgba(0,0,0,.08); }
th, td { padding: 5px 10px; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; font-family: ui-monospace, monospace; }
td.pass { background: #dff3e2; color: #176b2c; font-weight: 600; }
td.fail { background: #fbe0e0; color: #a1161b; font-weight: 600; }
td.xfail { background: #fdf0d5; color: #8a5a00; font-weight: 600; }
td.xpass { background: #e0ecfb; color: #1a4f8a; font-weight: 600; }
.badge { display: inline-block; padding: 3px 10px; border-radius: 12px; font-weight: 600; font-size: 13px; margin-left: 10px; }
.badge.pass { background: #2e9d4b; } .badge.xfail { background: #b7791f; } .badge.fail { background: #c9302c; } .badge.none { background: #6c7a89; }
.warnings { background: #fff4d6; border-left: 4px solid #b7791f; padding: 4px 14px; margin: 12px 0; }
.warnings h2 { margin-top: 6px; }
.plots img { max-width: 100%; display: block; margin: 0 0 14px 0; background: #fff; border: 1px solid #e1e4e8; }
.strip { display: flex; gap: 12px; overflow-x: auto; padding-bottom: 8px; }
.strip figure { margin: 0; flex: 0 0 auto; }
.strip img { height: 520px; border: 1px solid #d5d9df; display: block; }
figcaption { font-size: 12px; color: #555; padding-top: 3px; }
video { max-width: 100%; max-height: 720px; background: #000; }
details summary { cursor: pointer; color: #1d4f91; }
.muted { color: #777; font-size: 13px; }
)";

std::string html_number(double value) {
  if (!std::isfinite(value)) return "&ndash;";
  if (value == std::floor(value) && std::abs(value) < 1e12) return format("%.0f", value);
  return format("%.4g", value);
}

std::string data_uri_img(const fs::path& png, const std::string& alt, const std::string& extra = "") {
  return "<img" + extra + " alt=\"" + html_escape(alt) + "\" src=\"data:image/png;base64," + base64(read_file(png)) +
         "\">";
}

// Metrics keyed "<group>.<rest>", grouped by their first segment (objects excluded).
std::map<std::string, std::vector<std::pair<std::string, double>>> metric_groups(const RunRecord& record) {
  std::map<std::string, std::vector<std::pair<std::string, double>>> groups;
  for (const auto& [key, value] : record.metrics) {
    if (key.rfind("objects.", 0) == 0) continue;
    const auto dot = key.find('.');
    groups[dot == std::string::npos ? std::string() : key.substr(0, dot)].emplace_back(
        dot == std::string::npos ? key : key.substr(dot + 1), value);
  }
  return groups;
}

// Inputs may name files relative to the report's directory or by full path.
fs::path in_dir(const fs::path& dir, const fs::path& file) { return file.is_relative() ? dir / file : file; }

void key_value_table(std::ostringstream& html, const std::vector<std::pair<std::string, double>>& rows) {
  html << "<table><tr><th>metric</th><th>value</th></tr>\n";
  for (const auto& [name, value] : rows)
    html << "<tr><td>" << html_escape(name) << "</td><td class=\"num\">" << html_number(value) << "</td></tr>\n";
  html << "</table>\n";
}

}  // namespace


std::string frames_csv_text(const RunRecord& record) {
  std::map<int, const FrameSummary*> summaries;
  for (const auto& s : record.frame_summaries) summaries[s.frame] = &s;
  // Rows by frame, then object id (the objects map is sorted by id).
  std::map<int, std::vector<std::pair<const ObjectSeries*, const ObjectFrame*>>> rows;
  for (const auto& [id, series] : record.objects)
    for (const ObjectFrame& o : series.frames) rows[o.frame].emplace_back(&series, &o);

  std::string out =
      "frame,time_s,id,type,visible,truth_cells,x_m,z_m,truth_speed_kmh,truth_speed_mps,truth_orientation_deg,"
      "grid_speed_kmh,grid_speed_mps,grid_orientation_deg,cuboid_speed_kmh,cuboid_speed_mps,"
      "motion_orientation_deg,geometry_orientation_deg,ego_speed_kmh,track_id,track_speed_kmh,track_orientation_deg\n";
  for (const auto& [frame, objects] : rows) {
    const auto summary = summaries.find(frame);
    const std::string ego =
        summary != summaries.end() ? csv_number(summary->second->ego_speed_mps * kKmhPerMps) : std::string();
    for (const auto& [series, o] : objects) {
      out += std::to_string(o->frame) + ',' + csv_number(o->time_s) + ',' + csv_field(series->id) + ',' +
             csv_field(series->type) + ',' + (o->visible ? "1" : "0") + ',' + std::to_string(o->truth_cells) + ',' +
             csv_number(o->x_m) + ',' + csv_number(o->z_m) + ',' + csv_number(o->truth_speed_mps * kKmhPerMps) + ',' +
             csv_number(o->truth_speed_mps) + ',' + csv_number(o->truth_orientation_deg) + ',' +
             csv_optional(o->grid_speed_mps, kKmhPerMps) + ',' + csv_optional(o->grid_speed_mps) + ',' +
             csv_optional(o->grid_orientation_deg) + ',' + csv_optional(o->cuboid_speed_mps, kKmhPerMps) + ',' +
             csv_optional(o->cuboid_speed_mps) + ',' + csv_optional(o->motion_orientation_deg) + ',' +
             csv_optional(o->geometry_orientation_deg) + ',' + ego + ',' +
             (o->track_id >= 0 ? std::to_string(o->track_id) : std::string()) + ',' +
             csv_optional(o->track_speed_mps, kKmhPerMps) + ',' + csv_optional(o->track_orientation_deg) + '\n';
    }
  }
  return out;
}

void write_frames_csv(const RunRecord& record, const fs::path& file) { write_text_file(file, frames_csv_text(record)); }

std::string tracks_csv_text(const RunRecord& record) {
  std::string out =
      "frame,time_s,track_id,status,truth_id,x_m,z_m,vx_mps,vz_mps,speed_kmh,speed_sigma_kmh,orientation_deg,"
      "length_m,width_m,age,hits,moving\n";
  std::vector<const FrameSummary*> frames;
  for (const FrameSummary& s : record.frame_summaries) frames.push_back(&s);
  std::stable_sort(frames.begin(), frames.end(), [](const FrameSummary* a, const FrameSummary* b) { return a->frame < b->frame; });
  for (const FrameSummary* s : frames) {
    std::vector<const TrackFrame*> tracks;
    for (const TrackFrame& t : s->tracks) tracks.push_back(&t);
    std::stable_sort(tracks.begin(), tracks.end(), [](const TrackFrame* a, const TrackFrame* b) { return a->id < b->id; });
    for (const TrackFrame* t : tracks) {
      out += std::to_string(s->frame) + ',' + csv_number(s->time_s) + ',' + std::to_string(t->id) + ',' +
             (t->coasting ? "coasting" : "confirmed") + ',' + csv_field(t->truth_id) + ',' + csv_number(t->x_m) + ',' +
             csv_number(t->z_m) + ',' + csv_number(t->vx_mps) + ',' + csv_number(t->vz_mps) + ',' +
             csv_number(t->speed_mps * kKmhPerMps) + ',' + csv_number(t->speed_sigma_mps * kKmhPerMps) + ',' +
             csv_number(t->orientation_deg) + ',' + csv_number(t->length_m) + ',' + csv_number(t->width_m) + ',' +
             std::to_string(t->age) + ',' + std::to_string(t->hits) + ',' + (t->moving ? "1" : "0") + '\n';
    }
  }
  return out;
}

void write_tracks_csv(const RunRecord& record, const fs::path& file) { write_text_file(file, tracks_csv_text(record)); }

std::string sanitize_id(const std::string& id) {
  std::string out;
  for (const char c : id) {
    const bool safe = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    out += safe ? c : '_';
  }
  return safe_file_name(out);  // short enough for the file system (a 300-character SUMO id broke gnuplot)
}

std::vector<fs::path> write_plots(const RunRecord& record, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the plot directory (" + ec.message() + ")");

  std::map<int, const FrameSummary*> summaries;
  for (const auto& s : record.frame_summaries) summaries[s.frame] = &s;

  std::vector<Figure> figures;
  std::set<std::string> used;
  for (const auto& [id, series] : record.objects) {
    if (visible_frames(series) < kMinPlotFrames) continue;
    // Distinct ids can sanitize to one name: number the later ones.
    std::string name = sanitize_id(id);
    for (int k = 2; used.count(name); ++k) name = sanitize_id(id) + "_" + std::to_string(k);
    used.insert(name);
    Figure speed = speed_figure(record, series, summaries);
    speed.png = dir / ("speed_" + name + ".png");
    figures.push_back(std::move(speed));
    const bool has_motion = std::any_of(series.frames.begin(), series.frames.end(),
                                        [](const ObjectFrame& o) { return o.visible && o.motion_orientation_deg; });
    if (has_motion) {
      Figure orientation = orientation_figure(record, series);
      orientation.png = dir / ("orientation_" + name + ".png");
      figures.push_back(std::move(orientation));
    }
  }
  if (!record.frame_summaries.empty()) {
    Figure timing = timing_figure(record);
    timing.png = dir / "timing.png";
    figures.push_back(std::move(timing));
    Figure particles = particles_figure(record);
    particles.png = dir / "particles.png";
    figures.push_back(std::move(particles));
  }
  if (figures.empty()) return {};

  // One gnuplot process draws every figure from its own data file into a temporary PNG.
  TempFiles temp;
  std::ostringstream script;
  const std::string terminal = gnuplot_terminal(1000, 420);
  for (std::size_t i = 0; i < figures.size(); ++i) {
    const fs::path data = temp.add(dir / (".pgt_plot_" + std::to_string(i) + ".dat"));
    write_text_file(data, figures[i].data);
    const fs::path png_tmp = temp.add(figures[i].png.string() + ".tmp");
    script << "reset session\nset terminal " << terminal << "\n"
           << "set grid lc rgb '#dddddd'\nset key outside right top box opaque\n"
           << "DATA = " << gp_quote(data.filename().string()) << "\n"
           << "set output " << gp_quote(png_tmp.filename().string()) << "\n"
           << figures[i].commands << "unset output\n\n";
  }
  const fs::path script_file = temp.add(dir / ".pgt_plots.gp");
  const fs::path log = temp.add(dir / ".pgt_plots.log");
  write_text_file(script_file, script.str());
  run_tool({"gnuplot", script_file.filename().string()}, fs::absolute(log), (dir / "plots").string(), dir);

  std::vector<fs::path> written;
  for (const Figure& f : figures) {
    const fs::path png_tmp = f.png.string() + ".tmp";
    if (!fs::exists(png_tmp) || fs::file_size(png_tmp) == 0)
      throw std::runtime_error(f.png.string() + ": gnuplot wrote no image");
    fs::rename(png_tmp, f.png);
    written.push_back(f.png);
  }
  return written;
}

fs::path write_report_html(const RunRecord& record, const fs::path& dir, const std::vector<fs::path>& plots,
                           const std::vector<fs::path>& panels, const std::optional<fs::path>& video) {
  std::ostringstream html;
  const auto failed = std::count_if(record.checks.begin(), record.checks.end(), [](const CheckResult& c) { return c.unexpected_failure(); });
  const auto expected = std::count_if(record.checks.begin(), record.checks.end(), [](const CheckResult& c) { return !c.pass && c.expect_fail; });
  std::string badge;
  if (record.checks.empty()) badge = "<span class=\"badge none\">no checks</span>";
  else if (failed == 0 && expected == 0) badge = "<span class=\"badge pass\">all " + std::to_string(record.checks.size()) + " checks pass</span>";
  else if (failed == 0) badge = "<span class=\"badge xfail\">" + std::to_string(expected) + " of " + std::to_string(record.checks.size()) +
               " checks fail as expected</span>";
  else badge = "<span class=\"badge fail\">" + std::to_string(failed) + " of " + std::to_string(record.checks.size()) +
               " checks fail</span>";

  html << html_page_begin("pgt report: " + record.scenario, kCss)
       << "<header><h1>" << html_escape(record.scenario) << badge << "</h1>\n<div class=\"meta\">" << record.frames
       << " frames &middot; seed " << record.seed << " &middot; " << record.objects.size() << " objects</div></header>\n<main>\n";

  // What the run itself says a reader must know (the ego left, saw nobody, collided, ...).
  if (!record.warnings.empty()) {
    html << "<div class=\"warnings\"><h2>Warnings</h2>\n<ul>\n";
    for (const auto& w : record.warnings) html << "<li>" << html_escape(w) << "</li>\n";
    html << "</ul></div>\n";
  }

  // Checks first: they decide the exit status.
  html << "<h2>Checks</h2>\n";
  if (record.checks.empty()) {
    html << "<p class=\"muted\">The scenario defines no checks.</p>\n";
  } else {
    html << "<table><tr><th>metric</th><th>value</th><th>bound</th><th>result</th></tr>\n";
    for (const CheckResult& c : record.checks) {
      std::string bound;
      if (c.min && c.max) bound = "[" + html_number(*c.min) + ", " + html_number(*c.max) + "]";
      else if (c.min) bound = "&ge; " + html_number(*c.min);
      else if (c.max) bound = "&le; " + html_number(*c.max);
      html << "<tr><td>" << html_escape(c.metric) << "</td><td class=\"num\">"
           << (c.value ? html_number(*c.value) : std::string("not computed")) << "</td><td class=\"num\">" << bound
           << "</td><td class=\"" << c.status() << "\">" << c.status()
           << (c.expect_fail ? " <span class=\"muted\">(expected: " + html_escape(*c.expect_fail) + ")</span>" : std::string())
           << "</td></tr>\n";
    }
    html << "</table>\n";
  }

  // Per-object metrics: one row per object, one column per metric name; the grid's readings
  // (objects.<id>.<name>) and the object track's (objects.<id>.track.<name>) in two tables.
  std::map<std::string, std::map<std::string, double>> object_metrics, track_metrics;
  std::set<std::string> object_columns, track_columns;
  const std::string track_infix = ".track.";
  for (const auto& [key, value] : record.metrics) {
    if (key.rfind("objects.", 0) != 0) continue;
    const auto last = key.rfind('.');
    if (last <= 8) continue;
    const std::string name = key.substr(last + 1);
    const bool track = last > 8 + track_infix.size() - 1 &&
                       key.compare(last - track_infix.size() + 1, track_infix.size(), track_infix) == 0;
    const std::string id = key.substr(8, (track ? last - track_infix.size() + 1 : last) - 8);
    (track ? track_metrics : object_metrics)[id][name] = value;
    (track ? track_columns : object_columns).insert(name);
  }
  for (const auto& [title, table, columns] :
       {std::tuple{"Objects", &object_metrics, &object_columns}, std::tuple{"Object tracks", &track_metrics, &track_columns}}) {
    const auto& metrics_of = *table;
    html << "<h2>" << title << "</h2>\n";
    if (metrics_of.empty()) {
      html << "<p class=\"muted\">No per-object metrics.</p>\n";
      continue;
    }
    html << "<div style=\"overflow-x:auto\"><table><tr><th>id</th><th>type</th>";
    for (const auto& c : *columns) html << "<th>" << html_escape(c) << "</th>";
    html << "</tr>\n";
    for (const auto& [id, values] : metrics_of) {
      const auto series = record.objects.find(id);
      html << "<tr><td>" << html_escape(id) << "</td><td>"
           << (series != record.objects.end() ? html_escape(series->second.type) : std::string()) << "</td>";
      for (const auto& c : *columns) {
        const auto v = values.find(c);
        html << "<td class=\"num\">" << (v != values.end() ? html_number(v->second) : std::string("&ndash;")) << "</td>";
      }
      html << "</tr>\n";
    }
    html << "</table></div>\n";
  }

  // The other metric groups, the contract's first and then any others.
  auto groups = metric_groups(record);
  const std::vector<std::pair<std::string, std::string>> known = {{"grid", "Grid (cells against the ideal sensor)"},
                                                                   {"measurement", "Measurement quality"},
                                                                   {"tracks", "Object tracks (CLEAR MOT, IDF1; moving truth objects)"},
                                                                   {"timing_ms", "Timing (median ms per frame)"},
                                                                   {"particles", "Particles"},
                                                                   {"reconstruction", "Reconstruction (close pairs, paper Fig. 13-14)"}};
  for (const auto& [group, title] : known) {
    const auto it = groups.find(group);
    if (it == groups.end()) continue;
    html << "<h2>" << html_escape(title) << "</h2>\n";
    key_value_table(html, it->second);
    groups.erase(it);
  }
  for (const auto& [group, rows] : groups) {
    html << "<h2>" << html_escape(group.empty() ? std::string("Other metrics") : group) << "</h2>\n";
    key_value_table(html, rows);
  }

  if (!plots.empty()) {
    html << "<h2>Plots</h2>\n<div class=\"plots\">\n";
    for (const auto& p : plots) html << data_uri_img(in_dir(dir, p), p.filename().string()) << "\n";
    html << "</div>\n";
  }
  if (!panels.empty() || video) {
    html << "<h2>Panels</h2>\n<p class=\"muted\">Top: left camera with the reconstructed cuboids. Bottom: raw "
            "measurement, occupancy probability, speed labels (black static, red incoming, blue outgoing, yellow "
            "lateral).</p>\n";
    if (video) {
      const std::string src =
          (video->is_relative() ? *video : fs::path(fs::relative(*video, dir))).generic_string();
      html << "<video controls preload=\"metadata\" src=\"" << html_escape(src) << "\"></video>\n<p><a href=\""
           << html_escape(src) << "\">" << html_escape(src) << "</a></p>\n";
    }
    if (!panels.empty()) {
      html << "<div class=\"strip\">\n";
      for (const auto& p : panels)
        html << "<figure>" << data_uri_img(in_dir(dir, p), p.filename().string()) << "<figcaption>"
             << html_escape(p.filename().string()) << "</figcaption></figure>\n";
      html << "</div>\n";
    }
  }

  html << "<h2>Settings</h2>\n<details><summary>" << record.settings.size()
       << (record.settings.size() == 1 ? " parameter" : " parameters") << "</summary>\n"
       << "<table><tr><th>key</th><th>value</th></tr>\n";
  for (const auto& [key, value] : record.settings)
    html << "<tr><td>" << html_escape(key) << "</td><td>" << html_escape(value) << "</td></tr>\n";
  html << "</table></details>\n</main>\n" << html_page_end();

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create the report directory (" + ec.message() + ")");
  const fs::path file = dir / "report.html";
  write_text_file(file, html.str());
  return file;
}

fs::path write_video(const fs::path& frame_pattern, const fs::path& out_mp4, double fps, int start_number) {
  if (!(fps > 0) || !std::isfinite(fps)) throw std::runtime_error(out_mp4.string() + ": video frame rate must be > 0");
  // ffmpeg reads '%' in a path as a frame pattern and 'name:' as a protocol, so it runs in the
  // frames' folder and sees only names of the bench's own making; the user's path is ours to handle.
  const fs::path frames_dir = frame_pattern.has_parent_path() ? frame_pattern.parent_path() : fs::path(".");
  if (!fs::is_directory(frames_dir)) throw std::runtime_error(out_mp4.string() + ": no video frames in " + frames_dir.string());
  TempFiles temp;
  const fs::path tmp = temp.add(frames_dir / ".pgt-video.mp4");
  const fs::path log = temp.add(fs::absolute(frames_dir / ".pgt-video.log"));
  // yuv420p (what players accept) needs even sizes: pad by at most one pixel.
  run_tool({"ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-framerate", format("%.6g", fps), "-start_number",
            std::to_string(start_number), "-i", frame_pattern.filename().string(), "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-f", "mp4",
            tmp.filename().string()},
           log, out_mp4.string(), frames_dir);
  if (!fs::exists(tmp) || fs::file_size(tmp) == 0) throw std::runtime_error(out_mp4.string() + ": ffmpeg wrote nothing");
  std::error_code error;
  fs::rename(tmp, out_mp4, error);
  if (error) {  // another file system: copy, then the temporary goes with `temp`
    fs::copy_file(tmp, out_mp4, fs::copy_options::overwrite_existing, error);
    if (error) throw std::runtime_error(out_mp4.string() + ": cannot write: " + error.message());
  }
  return out_mp4;
}

}  // namespace pgt::eval
