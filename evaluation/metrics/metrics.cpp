#include "evaluation/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tracker/stereo/camera_model.h"
#include "evaluation/metrics/footprint_truth.h"
#include "evaluation/metrics/object_metrics.h"
#include "evaluation/metrics/stereo_quality.h"
#include "evaluation/metrics/track_matching.h"

namespace pgt::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double wrap360(double deg) {
  double d = std::fmod(deg, 360.0);
  return d < 0 ? d + 360.0 : d;
}
double wrap180(double deg) {  // (-180, 180]
  double d = wrap360(deg);
  return d > 180.0 ? d - 360.0 : d;
}
double degrees(double rad) { return rad * 180.0 / M_PI; }

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double circular_mean_deg(const std::vector<double>& deg) {
  double s = 0, c = 0;
  for (double d : deg) {
    s += std::sin(d * M_PI / 180.0);
    c += std::cos(d * M_PI / 180.0);
  }
  return deg.empty() ? kNaN : wrap360(degrees(std::atan2(s, c)));
}

struct MeanStd {
  double mean = kNaN, std = kNaN;
};
MeanStd mean_std(const std::vector<double>& v) {
  MeanStd out;
  if (v.empty()) return out;
  double sum = 0;
  for (double x : v) sum += x;
  out.mean = sum / static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - out.mean) * (x - out.mean);
  out.std = std::sqrt(ss / static_cast<double>(v.size()));
  return out;
}

std::vector<Eigen::Vector2d> rectangle(const Eigen::Vector2d& centre, double heading_rad, double length, double width) {
  const Eigen::Vector2d f(std::cos(heading_rad), std::sin(heading_rad)), s(-f.y(), f.x());
  return {centre + 0.5 * length * f + 0.5 * width * s, centre - 0.5 * length * f + 0.5 * width * s,
          centre - 0.5 * length * f - 0.5 * width * s, centre + 0.5 * length * f - 0.5 * width * s};
}

double signed_area(const std::vector<Eigen::Vector2d>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& w = p[(i + 1) % p.size()];
    a += u.x() * w.y() - w.x() * u.y();
  }
  return 0.5 * a;
}

// The metrics a check may name, besides objects.<id>.<field>.
const std::set<std::string>& object_fields() {
  static const std::set<std::string> f = {"speed_lag_frames",
                                          "speed_mae_kmh",
                                          "speed_mae_cuboid_kmh",
                                          "speed_converge_frames",
                                          "speed_mae_all_kmh",
                                          "orientation_motion_mae_deg",
                                          "orientation_truth_deg",
                                          "orientation_motion_mean_deg",
                                          "orientation_motion_std_deg",
                                          "orientation_geometry_mean_deg",
                                          "orientation_geometry_std_deg",
                                          "frames_visible",
                                          "frames_associated",
                                          "static_label_fraction",
                                          "dynamic_label_fraction",
                                          "track.speed_mae_kmh",
                                          "track.speed_lag_frames",
                                          "track.speed_mae_all_kmh",
                                          "track.speed_converge_frames",
                                          "track.orientation_mae_deg",
                                          "track.id_switches",
                                          "track.fragments",
                                          "track.frames_tracked"};
  return f;
}
const std::set<std::string>& global_metrics() {
  static const std::set<std::string> f = {
      "frames", "seed", "grid.velocity_rmse_mps", "grid.dynamic_tpr", "grid.dynamic_fpr",
      "grid.occupancy_precision", "grid.occupancy_recall", "grid.occupancy_precision_visible",
      "grid.occupancy_recall_visible", "grid.nees_mean", "timing_ms.sim", "timing_ms.render",
      "timing_ms.stereo", "timing_ms.measurement", "timing_ms.tracking", "timing_ms.reconstruction",
      "timing_ms.total", "timing_ms.objects", "tracks.mota", "tracks.motp_m", "tracks.idf1",
      "tracks.false_tracks_per_frame", "tracks.missed_fraction", "tracks.id_switches", "particles.mean", "particles.max", "reconstruction.close_pair_frames",
      "reconstruction.close_pairs_separated", "reconstruction.close_pairs_separated_no_motion"};
  return f;
}
bool is_measurement_metric(const std::string& m) {
  for (const char* what : {"precision", "recall", "measured_cells", "reference_cells"})
    for (const char* band : {"0_10m", "10_20m", "20_40m"})
      if (m == std::string("measurement.") + what + "_" + band) return true;
  return false;
}

// objects.<id>.<field> or objects.<id>.track.<field>: the field (ids may hold dots).
std::string field_of(const std::string& metric) {
  const auto last = metric.rfind('.');
  const std::string field = metric.substr(last + 1);
  const std::string track = ".track.";
  if (last >= 8 + track.size() && metric.compare(last - track.size() + 1, track.size(), track) == 0)
    return "track." + field;
  return field;
}
std::string object_of(const std::string& metric) {  // -> id
  return metric.substr(8, metric.size() - field_of(metric).size() - 9);
}

}  // namespace

TruthCells truth_cells(const render::StereoFrame& images, const stereo::StereoCamera& camera,
                       const grid::GridGeometry& geometry) {
  TruthCells out;
  const auto n = static_cast<std::size_t>(geometry.cell_count());
  out.key.assign(n, 0);
  std::vector<int> votes(n, 0);  // Boyer-Moore majority vote per cell
  // The depth was rendered from the left camera as posed in that frame: the rig's pitch plus the
  // body's (a fault the sensors suffer; the truth reprojects with it and stays exact).
  stereo::StereoCamera posed = camera;
  posed.pitch_deg += images.body_pitch_deg;
  const Eigen::Isometry3f ego_from_camera = stereo::ego_from_left_camera(posed);
  for (int v = 0; v < images.height; ++v) {
    for (int u = 0; u < images.width; ++u) {
      const auto p = static_cast<std::size_t>(v * images.width + u);
      const auto id = static_cast<int>(images.ids[p]);
      const float depth = images.depth[p];
      if (id == 0 || !std::isfinite(depth)) continue;
      const Eigen::Vector3f e = ego_from_camera * stereo::camera_point(camera, static_cast<float>(u), static_cast<float>(v), depth);
      const auto cell = geometry.cell_of(e.x(), e.z());
      if (!cell) continue;
      const auto c = static_cast<std::size_t>(*cell);
      if (votes[c] == 0) {
        out.key[c] = id;
        votes[c] = 1;
      } else {
        votes[c] += out.key[c] == id ? 1 : -1;
      }
    }
  }
  for (std::size_t c = 0; c < n; ++c)
    if (votes[c] > 0) ++out.cell_count[out.key[c]];
    else out.key[c] = 0;
  return out;
}

double convex_overlap_area(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b) {
  // Sutherland-Hodgman: clip a by each edge of b (both made counter-clockwise).
  std::vector<Eigen::Vector2d> subject = a, clip = b;
  if (signed_area(subject) < 0) std::reverse(subject.begin(), subject.end());
  if (signed_area(clip) < 0) std::reverse(clip.begin(), clip.end());
  for (std::size_t i = 0; i < clip.size() && !subject.empty(); ++i) {
    const Eigen::Vector2d p = clip[i], q = clip[(i + 1) % clip.size()];
    auto inside = [&](const Eigen::Vector2d& x) { return (q - p).x() * (x - p).y() - (q - p).y() * (x - p).x() >= 0; };
    std::vector<Eigen::Vector2d> next;
    for (std::size_t j = 0; j < subject.size(); ++j) {
      const Eigen::Vector2d s = subject[j], e = subject[(j + 1) % subject.size()];
      const bool s_in = inside(s), e_in = inside(e);
      if (s_in != e_in) {
        const Eigen::Vector2d d = e - s, edge = q - p;
        const double denom = edge.x() * d.y() - edge.y() * d.x();
        const double t = (edge.x() * (p - s).y() - edge.y() * (p - s).x()) / denom;
        next.push_back(s + t * d);
      }
      if (e_in) next.push_back(e);
    }
    subject = std::move(next);
  }
  return subject.size() < 3 ? 0.0 : std::abs(signed_area(subject));
}

std::optional<params::ParameterError> validate(const CheckSpec& check) {
  const std::string& m = check.metric;
  bool known = global_metrics().count(m) || is_measurement_metric(m);
  if (!known && m.rfind("objects.", 0) == 0 && m.rfind('.') > 8)
    known = object_fields().count(field_of(m)) > 0 && m.size() > field_of(m).size() + 9;
  if (known) return std::nullopt;
  return params::ParameterError{"checks", "unknown metric '" + m + "'"};
}

void require_known_metrics(const std::vector<CheckSpec>& checks) {
  for (const auto& c : checks)
    if (auto error = validate(c)) throw ScenarioError("scenario.yaml:" + std::to_string(c.line) + ": " + error->text());
}

MetricsAccumulator::MetricsAccumulator(const StageConfigs& configs, std::string scenario_name) : configs_(configs) {
  record_.scenario = std::move(scenario_name);
  record_.seed = configs.seed;
  record_.settings = configs.settings;
}

void MetricsAccumulator::add(const FrameOutput& out) {
  const sim::Frame& frame = out.frame;
  const grid::CellEstimates& e = out.estimates;
  const grid::GridGeometry& g = configs_.tracker.grid;
  const EvaluationConfig& ev = configs_.evaluation;
  const TruthCells truth = truth_cells(out.images, configs_.camera, g);
  std::map<int, const sim::Actor*> by_key;
  for (const auto& a : frame.actors) by_key[a.key] = &a;
  const auto& in_view = out.sensor.grid.in_view;
  const float occupied = static_cast<float>(configs_.tracker.occupied_threshold);

  // Footprint truth: the true boxes of the actors the camera sees (footprint_truth.h).
  std::vector<int> seen_keys;
  for (const auto& [key, count] : truth.cell_count)
    if (count >= ev.visible_min_cells) seen_keys.push_back(key);
  const std::vector<int> footprint = footprint_cells(frame.actors, seen_keys, g);

  // Grid metrics over the cells the camera can observe.
  std::map<int, std::pair<int, int>> static_cells;   // key -> (estimated occupied, labelled static)
  std::map<int, std::pair<int, int>> dynamic_cells;  // key -> (occupied cells, labelled dynamic)
  for (std::size_t i = 0; i < truth.key.size(); ++i) {
    if (!in_view.empty() && !in_view[i]) continue;
    const bool est_occupied = e.occupancy[i] >= occupied;
    const int key = truth.key[i];
    counts_.estimated_occupied += est_occupied;
    // Seen cells and the footprints of seen actors (a seen cell may lie just outside its box).
    // Scenery (buildings, poles) is static truth with zero velocity, but no object of its own; its
    // footprint truth is what the camera sees of it (the inside of a building is not knowable).
    const bool scenery = key != 0 && std::binary_search(frame.scenery_keys.begin(), frame.scenery_keys.end(), key);
    const bool footprint_occupied = footprint[i] != 0 || (key != 0 && (by_key.count(key) || scenery));
    counts_.footprint_truth_occupied += footprint_occupied;
    counts_.footprint_both_occupied += footprint_occupied && est_occupied;
    if (key == 0) continue;
    const auto it = by_key.find(key);
    if (it == by_key.end() && !scenery) continue;
    const bool moving = !scenery && it->second->speed_mps > ev.dynamic_speed_mps;
    const Eigen::Vector2d truth_velocity = scenery ? Eigen::Vector2d::Zero() : it->second->velocity_ego;
    ++counts_.truth_occupied;
    counts_.both_occupied += est_occupied;
    // Motion classification is judged where truth and the tracker agree the cell is occupied;
    // detection itself is grid.occupancy_recall.
    if (est_occupied && moving) {
      ++counts_.dynamic_truth;
      counts_.dynamic_hit += e.dynamic[i];
      ++dynamic_cells[key].first;
      dynamic_cells[key].second += e.dynamic[i];
    } else if (est_occupied) {
      ++counts_.static_truth;
      counts_.static_false += e.dynamic[i];
      if (!scenery) {
        ++static_cells[key].first;
        static_cells[key].second += e.dynamic[i] ? 0 : 1;
      }
    }
    if (est_occupied && e.has_velocity[i]) {
      const double ex = e.vx[i] - truth_velocity.x(), ez = e.vz[i] - truth_velocity.y();
      counts_.velocity_sq_error += ex * ex + ez * ez;
      ++counts_.velocity_cells;
      // NEES of the cell's velocity covariance, regularised by 0.01 (m/s)^2 per axis.
      const double a = e.var_vx[i] + 0.01, d = e.var_vz[i] + 0.01, b = e.cov_vxvz[i];
      const double det = a * d - b * b;
      if (det > 0) {
        counts_.nees += (d * ex * ex - 2 * b * ex * ez + a * ez * ez) / det;
        ++counts_.nees_cells;
      }
    }
  }

  // Per object: grid speed from its ground-truth cells (evaluation.object_speed), and its cuboid.
  // Each cell's weight is its occupancy (mean) or its occupancy times the inverse of its velocity
  // covariance, regularised by 0.01 (m/s)^2 per axis as the NEES (information): v = W^-1 sum W_i v_i.
  struct Fused {
    Eigen::Matrix2d weight = Eigen::Matrix2d::Zero();
    Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  };
  std::map<int, Fused> grid_fused;
  const bool information = ev.object_speed == ObjectSpeed::kInformation;
  for (std::size_t i = 0; i < truth.key.size(); ++i) {
    const int key = truth.key[i];
    if (key == 0 || !e.has_velocity[i] || !(e.occupancy[i] > 0)) continue;
    Eigen::Matrix2d w = Eigen::Matrix2d::Identity();
    if (information) {
      Eigen::Matrix2d c;
      c << e.var_vx[i] + 0.01, e.cov_vxvz[i], e.cov_vxvz[i], e.var_vz[i] + 0.01;
      w = c.inverse();
    }
    w *= e.occupancy[i];
    Fused& f = grid_fused[key];
    f.weight += w;
    f.weighted += w * Eigen::Vector2d(e.vx[i], e.vz[i]);
  }
  auto associate = [](const sim::Actor& actor, const std::vector<recon::Cuboid>& cuboids) {
    const auto truth_box = rectangle(actor.centre_ego, actor.heading_ego_rad, actor.length_m, actor.width_m);
    int best = -1;
    double best_overlap = 0, best_distance = 0;
    for (std::size_t k = 0; k < cuboids.size(); ++k) {
      std::vector<Eigen::Vector2d> corners;
      for (const auto& c : cuboids[k].corners_xz) corners.emplace_back(c.x(), c.y());
      const double overlap = convex_overlap_area(truth_box, corners);
      const double distance = (actor.centre_ego - cuboids[k].centre_xz.cast<double>()).norm();
      if (overlap <= 0) continue;
      if (best < 0 || overlap > best_overlap + 1e-9 || (std::abs(overlap - best_overlap) <= 1e-9 && distance < best_distance)) {
        best = static_cast<int>(k);
        best_overlap = overlap;
        best_distance = distance;
      }
    }
    return best;
  };
  // The object layer's reported tracks against every actor in range (track_matching.h).
  std::vector<TrackFrame> tracks;
  for (const objects::Track& t : out.tracks) {
    if (!t.reported()) continue;
    TrackFrame tf;
    tf.id = t.id;
    tf.x_m = t.position().x(), tf.z_m = t.position().y();
    tf.vx_mps = t.velocity().x(), tf.vz_mps = t.velocity().y();
    tf.speed_mps = t.speed_mps();
    tf.orientation_deg = t.orientation_deg(ev.dynamic_speed_mps);
    tf.speed_sigma_mps = t.speed_sigma_mps();
    tf.length_m = t.extent[0], tf.width_m = t.extent[1];
    tf.age = t.age, tf.hits = t.hits;
    for (const Eigen::Vector2d& c : t.corners()) tf.corners_xz.emplace_back(c.x(), c.y());
    tf.coasting = t.status == objects::TrackStatus::kCoasting;
    tf.moving = t.moving(ev.dynamic_speed_mps);
    tracks.push_back(std::move(tf));
  }
  std::vector<int> track_of_actor(frame.actors.size(), -1);
  {
    std::vector<MatchBox> truth_boxes, track_boxes;
    for (const auto& actor : frame.actors)
      truth_boxes.push_back({actor.centre_ego, rectangle(actor.centre_ego, actor.heading_ego_rad, actor.length_m, actor.width_m)});
    for (const TrackFrame& t : tracks) {
      MatchBox b{{t.x_m, t.z_m}, {}};
      for (const auto& [x, z] : t.corners_xz) b.corners.emplace_back(x, z);
      track_boxes.push_back(std::move(b));
    }
    std::vector<int> previous(frame.actors.size(), -1);  // each actor's track of the previous frame, by index
    for (std::size_t a = 0; a < frame.actors.size(); ++a) {
      const auto last = last_track_of_actor_.find(frame.actors[a].id);
      if (last == last_track_of_actor_.end()) continue;
      for (std::size_t t = 0; t < tracks.size(); ++t)
        if (tracks[t].id == last->second) previous[a] = static_cast<int>(t);
    }
    last_track_of_actor_.clear();
    for (const auto& [a, t] : match_tracks(truth_boxes, track_boxes, ev.track_gate_m, previous)) {
      track_of_actor[static_cast<std::size_t>(a)] = t;
      tracks[static_cast<std::size_t>(t)].truth_id = frame.actors[static_cast<std::size_t>(a)].id;
      last_track_of_actor_[frame.actors[static_cast<std::size_t>(a)].id] = tracks[static_cast<std::size_t>(t)].id;
    }
  }
  std::vector<TrackTally::Truth> moving_truth;

  std::vector<std::pair<const sim::Actor*, ObjectFrame*>> visible;
  for (std::size_t a = 0; a < frame.actors.size(); ++a) {
    const sim::Actor& actor = frame.actors[a];
    ObjectSeries& series = record_.objects[actor.id];
    series.id = actor.id;
    series.type = sim::to_string(actor.type);
    ObjectFrame f;
    f.frame = frame.index;
    f.time_s = frame.time_s;
    const auto cells = truth.cell_count.find(actor.key);
    f.truth_cells = cells == truth.cell_count.end() ? 0 : cells->second;
    f.visible = f.truth_cells >= ev.visible_min_cells;
    f.truth_speed_mps = actor.speed_mps;
    f.truth_orientation_deg = actor.speed_mps > ev.dynamic_speed_mps
                                  ? wrap360(degrees(std::atan2(actor.velocity_ego.y(), actor.velocity_ego.x())))
                                  : wrap360(degrees(actor.heading_ego_rad));
    f.x_m = actor.centre_ego.x();
    f.z_m = actor.centre_ego.y();
    if (const auto fused = grid_fused.find(actor.key); fused != grid_fused.end() && fused->second.weight.determinant() > 0) {
      const Eigen::Vector2d v = fused->second.weight.ldlt().solve(fused->second.weighted);
      f.grid_speed_mps = v.norm();
      f.grid_orientation_deg = wrap360(degrees(std::atan2(v.y(), v.x())));
    }
    if (f.visible) {
      f.cuboid = associate(actor, out.objects.objects);
      f.cuboid_no_motion = associate(actor, out.objects_no_motion.objects);
      if (f.cuboid >= 0) {
        const recon::Cuboid& c = out.objects.objects[static_cast<std::size_t>(f.cuboid)];
        f.cuboid_speed_mps = c.has_motion ? c.speed_mps : 0.0;
        if (c.motion_orientation_valid) f.motion_orientation_deg = c.motion_orientation_deg;
        f.geometry_orientation_deg = c.geometry_orientation_deg;
      }
    }
    if (const int t = track_of_actor[a]; t >= 0) {
      const TrackFrame& tf = tracks[static_cast<std::size_t>(t)];
      f.track_id = tf.id;
      f.track_speed_mps = tf.speed_mps;
      f.track_orientation_deg = tf.orientation_deg;
      f.track_distance_m = (actor.centre_ego - Eigen::Vector2d(tf.x_m, tf.z_m)).norm();
    }
    if (f.visible && actor.speed_mps > ev.dynamic_speed_mps)
      moving_truth.push_back({actor.id, f.track_id, f.track_distance_m.value_or(0.0)});
    series.frames.push_back(f);
    if (f.visible) visible.emplace_back(&actor, &series.frames.back());
  }
  int false_tracks = 0;  // moving tracks that stand for no actor
  for (const TrackFrame& t : tracks) false_tracks += t.truth_id.empty() && t.moving;
  track_tally_.add_frame(moving_truth, false_tracks);

  for (const auto& [key, cells] : static_cells) {
    auto& tally = static_tally_[by_key.at(key)->id];
    tally.first += cells.first;
    tally.second += cells.second;
  }
  for (const auto& [key, cells] : dynamic_cells) {
    auto& tally = dynamic_tally_[by_key.at(key)->id];
    tally.first += cells.first;
    tally.second += cells.second;
  }

  // Separation of close pairs (paper Fig. 13-14): both associated, to different cuboids.
  for (std::size_t a = 0; a < visible.size(); ++a) {
    for (std::size_t b = a + 1; b < visible.size(); ++b) {
      if ((visible[a].first->centre_ego - visible[b].first->centre_ego).norm() >= ev.close_pair_m) continue;
      ++counts_.pair_frames;
      const ObjectFrame& fa = *visible[a].second;
      const ObjectFrame& fb = *visible[b].second;
      counts_.pairs_separated += fa.cuboid >= 0 && fb.cuboid >= 0 && fa.cuboid != fb.cuboid;
      counts_.pairs_separated_no_motion += fa.cuboid_no_motion >= 0 && fb.cuboid_no_motion >= 0 && fa.cuboid_no_motion != fb.cuboid_no_motion;
    }
  }

  // Stereo against the ideal sensor, every few frames.
  if (out.sensor.sensor == stereo::Sensor::kStereo && ev.measurement_every > 0 && index_ % ev.measurement_every == 0) {
    if (!ideal_) {
      stereo::StereoConfig ideal_config = configs_.stereo;
      ideal_config.sensor = stereo::Sensor::kIdeal;
      ideal_config.ideal_sigma_d_px = 0.0;
      ideal_ = std::make_unique<stereo::StereoFrontEnd>(configs_.camera, ideal_config, g);
    }
    const stereo::FrameResult reference = ideal_->process_depth(out.depth);
    const auto quality = measurement_quality(out.sensor.grid, reference.grid, configs_.camera);
    for (const auto& band : quality.bands) {
      const std::string suffix = std::to_string(static_cast<int>(band.band.z_min_m)) + "_" +
                                 std::to_string(static_cast<int>(band.band.z_max_m)) + "m";
      auto& sums = quality_sums_[suffix];
      sums[0] += band.measured_cells;
      sums[1] += band.measured_matched;
      sums[2] += band.reference_cells;
      sums[3] += band.reference_matched;
    }
  }

  FrameSummary s;
  s.frame = frame.index;
  s.time_s = frame.time_s;
  s.ego_speed_mps = frame.ego.speed_mps;
  s.ego_yaw_rate_rps = frame.ego.yaw_rate_rps;
  s.particles = out.particles;
  s.cuboids = static_cast<int>(out.objects.objects.size());
  s.tracks = std::move(tracks);
  s.sim_ms = out.timings.sim;
  s.render_ms = out.timings.render;
  s.stereo_ms = out.timings.stereo;
  s.measurement_ms = out.timings.measurement;
  s.tracking_ms = out.timings.tracking;
  s.reconstruction_ms = out.timings.reconstruction;
  s.objects_ms = out.timings.objects;
  s.total_ms = out.timings.total();
  record_.frame_summaries.push_back(s);
  ++index_;
}

RunRecord MetricsAccumulator::finish(const std::vector<CheckSpec>& checks) {
  RunRecord r = record_;
  r.frames = index_;
  auto& m = r.metrics;

  std::vector<double> sim, render, stereo_ms, measurement, tracking, reconstruction, objects_ms, total, particles;
  for (const auto& f : r.frame_summaries) {
    sim.push_back(f.sim_ms);
    render.push_back(f.render_ms);
    stereo_ms.push_back(f.stereo_ms);
    measurement.push_back(f.measurement_ms);
    tracking.push_back(f.tracking_ms);
    reconstruction.push_back(f.reconstruction_ms);
    objects_ms.push_back(f.objects_ms);
    total.push_back(f.total_ms);
    particles.push_back(static_cast<double>(f.particles));
  }
  m["timing_ms.sim"] = median(sim);
  m["timing_ms.render"] = median(render);
  m["timing_ms.stereo"] = median(stereo_ms);
  m["timing_ms.measurement"] = median(measurement);
  m["timing_ms.tracking"] = median(tracking);
  m["timing_ms.reconstruction"] = median(reconstruction);
  m["timing_ms.objects"] = median(objects_ms);
  m["timing_ms.total"] = median(total);
  m["particles.mean"] = particles.empty() ? kNaN : mean_std(particles).mean;
  m["particles.max"] = particles.empty() ? kNaN : *std::max_element(particles.begin(), particles.end());

  const Counts& c = counts_;
  auto ratio = [](double a, double b) { return b > 0 ? a / b : kNaN; };
  m["grid.velocity_rmse_mps"] = c.velocity_cells ? std::sqrt(c.velocity_sq_error / c.velocity_cells) : kNaN;
  m["grid.nees_mean"] = ratio(c.nees, static_cast<double>(c.nees_cells));
  m["grid.dynamic_tpr"] = ratio(c.dynamic_hit, c.dynamic_truth);
  m["grid.dynamic_fpr"] = ratio(c.static_false, c.static_truth);
  m["grid.occupancy_precision"] = ratio(c.footprint_both_occupied, c.estimated_occupied);
  m["grid.occupancy_recall"] = ratio(c.footprint_both_occupied, c.footprint_truth_occupied);
  m["grid.occupancy_precision_visible"] = ratio(c.both_occupied, c.estimated_occupied);
  m["grid.occupancy_recall_visible"] = ratio(c.both_occupied, c.truth_occupied);
  m["reconstruction.close_pair_frames"] = static_cast<double>(c.pair_frames);
  m["reconstruction.close_pairs_separated"] = ratio(c.pairs_separated, c.pair_frames);
  m["reconstruction.close_pairs_separated_no_motion"] = ratio(c.pairs_separated_no_motion, c.pair_frames);
  for (const auto& [band, sums] : quality_sums_) {
    m["measurement.precision_" + band] = ratio(sums[1], sums[0]);
    m["measurement.recall_" + band] = ratio(sums[3], sums[2]);
    m["measurement.measured_cells_" + band] = sums[0];
    m["measurement.reference_cells_" + band] = sums[2];
  }

  if (configs_.objects.enabled)
    for (const auto& [key, value] : track_tally_.metrics()) m[key] = value;

  const double dynamic_speed = configs_.evaluation.dynamic_speed_mps;
  for (const auto& [id, series] : r.objects) {
    const std::string p = "objects." + id + ".";
    std::vector<const ObjectFrame*> vis;
    for (const auto& f : series.frames)
      if (f.visible) vis.push_back(&f);
    m[p + "frames_visible"] = static_cast<double>(vis.size());
    const ObjectSpeedFigures speed = object_speed_figures(series, dynamic_speed);
    m[p + "speed_lag_frames"] = speed.speed_lag_frames;
    m[p + "speed_mae_kmh"] = speed.speed_mae_kmh;
    m[p + "speed_mae_cuboid_kmh"] = speed.speed_mae_cuboid_kmh;
    m[p + "speed_converge_frames"] = speed.speed_converge_frames;
    m[p + "speed_mae_all_kmh"] = speed.speed_mae_all_kmh;
    m[p + "orientation_motion_mae_deg"] = speed.orientation_motion_mae_deg;
    if (configs_.objects.enabled) {
      const ObjectSpeedFigures track = object_speed_figures(series, dynamic_speed, Estimate::kTrack);
      const TrackContinuity continuity = track_continuity(series);
      int tracked = 0;
      for (const ObjectFrame* f : vis) tracked += f->track_id >= 0;
      m[p + "track.speed_mae_kmh"] = track.speed_mae_kmh;
      m[p + "track.speed_lag_frames"] = track.speed_lag_frames;
      m[p + "track.speed_mae_all_kmh"] = track.speed_mae_all_kmh;
      m[p + "track.speed_converge_frames"] = track.speed_converge_frames;
      m[p + "track.orientation_mae_deg"] = track.orientation_mae_converged_deg;
      m[p + "track.id_switches"] = continuity.id_switches;
      m[p + "track.fragments"] = continuity.fragments;
      m[p + "track.frames_tracked"] = tracked;
    }
    int associated = 0;
    std::vector<double> truth_deg, motion_diff, geometry_diff;
    for (const ObjectFrame* f : vis) {
      associated += f->cuboid >= 0;
      if (f->truth_speed_mps <= dynamic_speed) continue;
      truth_deg.push_back(f->truth_orientation_deg);
      if (f->motion_orientation_deg) motion_diff.push_back(wrap180(*f->motion_orientation_deg - f->truth_orientation_deg));
      if (f->geometry_orientation_deg) {
        double d = wrap180(*f->geometry_orientation_deg - f->truth_orientation_deg);
        if (d > 90) d -= 180;  // modulo 180: the nearer of theta and theta + 180
        if (d <= -90) d += 180;
        geometry_diff.push_back(d);
      }
    }
    m[p + "frames_associated"] = associated;
    const double truth_mean = circular_mean_deg(truth_deg);
    m[p + "orientation_truth_deg"] = truth_mean;
    const MeanStd motion = mean_std(motion_diff), geometry = mean_std(geometry_diff);
    m[p + "orientation_motion_mean_deg"] = motion_diff.empty() ? kNaN : wrap360(truth_mean + motion.mean);
    m[p + "orientation_motion_std_deg"] = motion.std;
    m[p + "orientation_geometry_mean_deg"] = geometry_diff.empty() ? kNaN : wrap360(truth_mean + geometry.mean);
    m[p + "orientation_geometry_std_deg"] = geometry.std;
    const auto tally = static_tally_.find(id);
    m[p + "static_label_fraction"] =
        tally == static_tally_.end() ? kNaN : ratio(tally->second.second, tally->second.first);
    const auto moving = dynamic_tally_.find(id);
    m[p + "dynamic_label_fraction"] =
        moving == dynamic_tally_.end() ? kNaN : ratio(moving->second.second, moving->second.first);
  }

  for (const auto& check : checks) {
    if (check.metric.rfind("objects.", 0) == 0 && !r.objects.count(object_of(check.metric)))
      throw ScenarioError("scenario.yaml:" + std::to_string(check.line) + ": checks: no actor '" +
                          object_of(check.metric) + "' in this run (metric " + check.metric + ")");
    CheckResult result;
    result.metric = check.metric;
    result.min = check.min;
    result.max = check.max;
    result.expect_fail = check.expect_fail;
    const auto it = m.find(check.metric);
    if (check.metric == "frames") result.value = r.frames;
    else if (check.metric == "seed") result.value = static_cast<double>(r.seed);
    else if (it != m.end() && std::isfinite(it->second)) result.value = it->second;
    result.pass = result.value && (!check.min || *result.value >= *check.min) && (!check.max || *result.value <= *check.max);
    r.checks.push_back(result);
  }
  return r;
}

}  // namespace pgt::eval
