#include "tracker/objects/object_tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "tracker/objects/assignment.h"

namespace pgt::objects {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

double wrap_pi(double a) {  // [0, pi)
  a = std::fmod(a, kPi);
  return a < 0 ? a + kPi : a;
}
double wrap_half_pi(double a) {  // (-pi/2, pi/2]
  a = wrap_pi(a);
  return a > kPi / 2 ? a - kPi : a;
}

int motion_size(MotionModel model) {
  return model == MotionModel::kConstantAcceleration || model == MotionModel::kInteractingVelocityAcceleration ? 6 : 4;
}
constexpr double kMinExtent_m = 0.05;
constexpr double kWidestVehicle_m = 2.6;  // the widest road vehicle allowed (US; 2.55 m in the EU)
constexpr double kEndOnMaxAngle_rad = 20.0 * kPi / 180.0;  // a vehicle seen end-on: its axis this close to the ray

// The track's state and covariance: its hypotheses combined by their probabilities (IMM's
// combination; one hypothesis is itself). The extents are copied out, kept above kMinExtent_m.
void combine(Track& t) {
  const auto n = t.hypotheses.front().state.size();
  for (MotionHypothesis& h : t.hypotheses)
    for (int i = 0; i < 2; ++i) h.state(n - 2 + i) = std::max(h.state(n - 2 + i), kMinExtent_m);
  t.state = Eigen::VectorXd::Zero(n);
  for (const MotionHypothesis& h : t.hypotheses) t.state += h.probability * h.state;
  t.covariance = Eigen::MatrixXd::Zero(n, n);
  for (const MotionHypothesis& h : t.hypotheses) {
    const Eigen::VectorXd d = h.state - t.state;
    t.covariance += h.probability * (h.covariance + d * d.transpose());
  }
  t.extent = {t.state(n - 2), t.state(n - 1)};
}

// The extents (the state's last two entries) exchanged, in every hypothesis.
void swap_extents(Track& t) {
  for (MotionHypothesis& h : t.hypotheses) {
    const auto n = h.state.size();
    std::swap(h.state(n - 2), h.state(n - 1));
    h.covariance.row(n - 2).swap(h.covariance.row(n - 1));
    h.covariance.col(n - 2).swap(h.covariance.col(n - 1));
  }
  combine(t);
}

// One measurement: a cluster, or the fragments of one object merged inside a track's box.
struct Measurement {
  Cluster cells;
  std::vector<int> clusters;  // indices into the frame's clusters, largest first
  double fit_angle = 0;       // the L-shape angle of the cells, [0, pi/2)
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // of the cells' bounding circle ...
  double radius = 0;                                 // ... and its radius, m
};

// The L-shape angle of a measurement's cells, with the fit's settings.
double fit_angle_of(const Cluster& cells, const ObjectConfig& config) {
  return l_shape_angle(cells, config.fit_step_deg, config.fit_min_distance_m);
}

// The circle around the cells (centroid, farthest cell): a cheap first test of nearness.
std::pair<Eigen::Vector2d, double> bounding_circle(const Cluster& cells) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const CellPoint& c : cells) centre += c.xz;
  centre /= static_cast<double>(std::max<std::size_t>(cells.size(), 1));
  double radius = 0;
  for (const CellPoint& c : cells) radius = std::max(radius, (c.xz - centre).norm());
  return {centre, radius};
}

}  // namespace

void turn_axes(Track& t, double angle, double extent_noise) {
  const double b = wrap_pi(angle);
  double turn = std::abs(wrap_half_pi(b - t.axis_angle_rad));
  if (turn > kPi / 4) swap_extents(t), turn = kPi / 2 - turn;
  t.axis_angle_rad = b;
  if (extent_noise <= 0 || turn <= 0) return;
  // A box of extents e0 x e1 along axes turned by theta spans e0 cos + e1 sin along the old first
  // axis: which of the two boxes is the object's, the view cannot tell, so each extent is uncertain
  // by the other times sin theta.
  const double s = std::sin(turn);
  for (MotionHypothesis& h : t.hypotheses) {
    const auto n = h.state.size();
    const double e0 = h.state(n - 2), e1 = h.state(n - 1);
    h.covariance(n - 2, n - 2) += extent_noise * (e1 * s) * (e1 * s);
    h.covariance(n - 1, n - 1) += extent_noise * (e0 * s) * (e0 * s);
  }
  combine(t);
}

Cluster ObjectTracker::cells_of_track(const Track& t, const Cluster& cells, std::array<bool, 2>* cut_along) const {
  // An established track knows its extents: cells of the measurement beyond its predicted box by
  // more than the merge margin and three sigma of the box's end along each axis belong to something else
  // (the reconstruction joins a car with the walker beside it, or two cars). A view still growing
  // the box (an extent not yet measured, its sigma large) keeps every cell.
  if (!t.reported() || t.hits < config_.confirm_window || !heading_known(t)) return cells;
  const auto n = t.state.size();
  std::array<double, 2> reach{};
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d a = axis(t.axis_angle_rad, i);
    const double position_var = a.dot(t.covariance.block<2, 2>(0, 0) * a);
    const double extent_var = 0.25 * t.covariance(static_cast<Eigen::Index>(n) - 2 + i, static_cast<Eigen::Index>(n) - 2 + i);
    reach[static_cast<std::size_t>(i)] = 0.5 * t.extent[static_cast<std::size_t>(i)] + config_.merge_margin_m + 3.0 * std::sqrt(position_var + extent_var);
  }
  // Cells across which the box spans but beyond an end along its motion say the object goes on
  // there (a truck's side coming into view), where they are at least min_cluster_cells, as high as
  // a road user (objects.min_top_m: camera noise leaves low cells beyond a box) and beyond the box's
  // smear along their rays, either way: that end is then not seen (reference_measurement), and the
  // box grows towards them by the reach above each frame. (Kept to its clipped box, a truck first
  // seen at its rear stayed 3.5 m long for 80 frames on SUMO's A10KW while its side started a track
  // of its own: docs/tracks.md, "A box's end the view cuts off".)
  Cluster inside;
  std::array<int, 2> beyond{};
  for (const CellPoint& c : cells) {
    const Eigen::Vector2d d = c.xz - t.position();
    const double along = d.dot(axis(t.axis_angle_rad, 0));
    if (std::abs(d.dot(axis(t.axis_angle_rad, 1))) > reach[1]) continue;
    if (std::abs(along) <= reach[0]) {
      inside.push_back(c);
      continue;
    }
    int& side = beyond[along > 0 ? 1 : 0];
    if (side >= config_.min_cluster_cells || c.top_m < config_.min_top_m) continue;  // enough already, or low
    const double smear = smear_reach_m(c.xz);
    if (!inside_box_or_its_smear(t, c.xz, config_.merge_margin_m, smear, true) &&
        !inside_box_or_its_smear(t, c.xz, config_.merge_margin_m, smear, false))
      ++side;
  }
  if (static_cast<int>(inside.size()) < config_.min_cluster_cells) return cells;
  if (cut_along)
    for (std::size_t e = 0; e < 2; ++e) (*cut_along)[e] = beyond[e] >= config_.min_cluster_cells;
  return inside;
}

const char* to_string(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTentative: return "tentative";
    case TrackStatus::kConfirmed: return "confirmed";
    case TrackStatus::kCoasting: return "coasting";
  }
  return "?";
}

double Track::orientation_deg(double moving_mps) const {
  const double a = speed_mps() > moving_mps ? std::atan2(state(3), state(2)) : axis_angle_rad;
  const double d = std::fmod(a * 180.0 / kPi, 360.0);
  return d < 0 ? d + 360.0 : d;
}

double Track::speed_sigma_mps() const {
  const double speed = speed_mps();
  const Eigen::Matrix2d p = covariance.block<2, 2>(2, 2);
  if (speed <= 0) return std::sqrt(0.5 * p.trace());
  const Eigen::Vector2d u = velocity() / speed;
  return std::sqrt(std::max(0.0, u.dot(p * u)));
}

std::array<Eigen::Vector2d, 4> Track::corners(double margin) const {
  const Eigen::Vector2d a = axis(axis_angle_rad, 0) * (0.5 * extent[0] + margin), b = axis(axis_angle_rad, 1) * (0.5 * extent[1] + margin);
  const Eigen::Vector2d c = position();
  return {c + a + b, c - a + b, c - a - b, c + a - b};
}

std::vector<grid::VelocityHint> ObjectTracker::velocity_hints() const {
  std::vector<grid::VelocityHint> out;
  for (const Track& t : tracks_) {
    if (t.status != TrackStatus::kConfirmed || t.measurement < 0 || !t.moving(config_.heading_min_speed_mps)) continue;
    grid::VelocityHint h;
    h.x_m = t.state(0), h.z_m = t.state(1);
    h.axis_rad = t.axis_angle_rad;
    h.half_length_m = 0.5 * t.extent[0], h.half_width_m = 0.5 * t.extent[1];
    h.vx_mps = t.state(2), h.vz_mps = t.state(3);
    h.var_vx = t.covariance(2, 2), h.var_vz = t.covariance(3, 3), h.cov_vxvz = t.covariance(2, 3);
    out.push_back(h);
  }
  return out;
}

bool inside_box(const Track& t, const Eigen::Vector2d& p, double margin) {
  const Eigen::Vector2d d = p - t.position();
  return std::abs(d.dot(axis(t.axis_angle_rad, 0))) <= 0.5 * t.extent[0] + margin &&
         std::abs(d.dot(axis(t.axis_angle_rad, 1))) <= 0.5 * t.extent[1] + margin;
}

bool inside_box_or_its_smear(const Track& t, const Eigen::Vector2d& p, double margin, double reach_m, bool away) {
  if (reach_m <= 0 || p.norm() < 1e-9) return inside_box(t, p, margin);
  // The segment p + s u, s in [0, reach_m], clipped to each axis's slab of the grown box (s = 0 is
  // p itself, so the segment's test is also the point's).
  const Eigen::Vector2d u = (away ? 1.0 : -1.0) * p.normalized(), d = p - t.position();
  double from = 0, to = reach_m;
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d a = axis(t.axis_angle_rad, i);
    const double half = 0.5 * t.extent[static_cast<std::size_t>(i)] + margin, offset = d.dot(a), step = u.dot(a);
    if (std::abs(step) < 1e-12) {
      if (std::abs(offset) > half) return false;
      continue;
    }
    const double s0 = (-half - offset) / step, s1 = (half - offset) / step;
    from = std::max(from, std::min(s0, s1));
    to = std::min(to, std::max(s0, s1));
    if (from > to) return false;
  }
  return true;
}

// The azimuths (as x / z) of a track's box grown by `margin`; every azimuth where a corner is not
// in front of the camera.
static std::pair<double, double> azimuth_span(const Track& t, double margin) {
  double lo = kInf, hi = -kInf;
  for (const Eigen::Vector2d& c : t.corners(margin)) {
    if (c.y() <= 1e-3) return {-kInf, kInf};
    lo = std::min(lo, c.x() / c.y()), hi = std::max(hi, c.x() / c.y());
  }
  return {lo, hi};
}

double ObjectTracker::width_across_ray(const Track& t) const {
  const double range = t.position().norm();
  if (range < 1e-9) return 0.0;
  const Eigen::Vector2d across(-t.position().y() / range, t.position().x() / range);
  double width = 0;
  for (int i = 0; i < 2; ++i) width += t.extent[static_cast<std::size_t>(i)] * std::abs(axis(t.axis_angle_rad, i).dot(across));
  return width;
}

bool ObjectTracker::vehicle_wide(double width_m) const {
  return width_m >= config_.face_min_width_m && width_m <= kWidestVehicle_m + 2 * config_.merge_margin_m;
}

bool ObjectTracker::takes_smear(const Track& t) const {
  // A face as wide across the ray as a vehicle's (objects.face_min_width_m, as for the ranked
  // ends): the smear in front of a walker would reach the walker it passes behind or before.
  return config_.merge_smear_sigmas > 0 && width_across_ray(t) >= config_.face_min_width_m;
}

bool ObjectTracker::takes_step(const Track& t) const {
  // A vehicle seen head-on or from behind: its motion (a new track's: the axis nearer the ray)
  // within kEndOnMaxAngle of the ray (a car seen from its side shows no step along the ray), its
  // face across it as wide as a vehicle's and no wider than the widest road vehicle's (2.55 m in
  // the EU, 2.6 m in the US) and the margin: a wider box is several objects the reconstruction
  // joined (a walker beside a car), and its "farther face" would be the next road user. A track
  // still measuring its box (a confirmed one before it is established) takes no step: the cells
  // behind a partial view are as likely clutter.
  const double range = t.position().norm();
  if (config_.face_step_m <= 0 || range < 1e-9) return false;
  const bool born = t.hits <= 1;
  if (!born && (t.hits < config_.confirm_window || !heading_known(t))) return false;
  const Eigen::Vector2d ray = t.position() / range;
  const Eigen::Vector2d length_way = born ? ray : Eigen::Vector2d(t.velocity() / t.speed_mps());
  const int along = std::abs(axis(t.axis_angle_rad, 0).dot(length_way)) >= std::abs(axis(t.axis_angle_rad, 1).dot(length_way)) ? 0 : 1;
  if (std::abs((born ? axis(t.axis_angle_rad, along) : length_way).dot(ray)) < std::cos(kEndOnMaxAngle_rad)) return false;
  return vehicle_wide(t.extent[static_cast<std::size_t>(1 - along)]);
}

bool ObjectTracker::mostly_behind_face(const Track& t, const Cluster& cells) const {
  int behind = 0;
  for (const CellPoint& c : cells) behind += inside_box_or_its_smear(t, c.xz, config_.merge_margin_m, config_.face_step_m, false);
  return behind >= config_.merge_fraction * static_cast<double>(cells.size());
}

double ObjectTracker::smear_reach_m(const Eigen::Vector2d& p) const {
  const double depth = std::max(p.y(), 0.5);
  return config_.merge_smear_sigmas * depth * depth * config_.disparity_sigma_px / (view_.baseline_m * view_.focal_px);
}

ObjectTracker::ObjectTracker(const ObjectConfig& config, const SensorView& view) : config_(config), view_(view) {}

bool ObjectTracker::heading_known(const Track& t) const {
  const double speed = t.speed_mps();
  if (speed <= config_.heading_min_speed_mps) return false;
  const Eigen::Vector2d across(-t.state(3) / speed, t.state(2) / speed);
  const double sigma_across = std::sqrt(std::max(0.0, across.dot(t.covariance.block<2, 2>(2, 2) * across)));
  return std::atan2(sigma_across, speed) * 180.0 / kPi < config_.heading_sigma_max_deg;
}

double ObjectTracker::wide_face_sigma_px(const Track& t) const {
  const double full = config_.face_disparity_sigma_px;
  const std::vector<double>& z = t.recent_depths_m;
  if (config_.face_lock_rate_px <= 0 || z.size() < 2) return full;
  // The disparity's change per frame, f b dz / z^2, from the depths the track itself has had (not
  // its predicted velocity, which lags a ramp: on follow_leader that lag alone read as 0.04 px a
  // frame at a constant gap, and kept the face believed as little as a moving one).
  const double depth = std::max(t.state(1), 0.5);
  const double rate = view_.baseline_m * view_.focal_px * std::abs(z.back() - z.front()) /
                      (static_cast<double>(z.size() - 1) * depth * depth);
  const double steady = config_.face_steady_sigma_px;
  return std::sqrt(steady * steady + (full * full - steady * steady) * std::min(1.0, rate / config_.face_lock_rate_px));
}

double ObjectTracker::turn_extent_noise(const Track& t) const {
  return heading_known(t) ? config_.turn_extent_noise : 0.0;
}

double ObjectTracker::axis_angle_for(const Track& t, double fit_angle) const {
  return heading_known(t) ? std::atan2(t.state(3), t.state(2)) : fit_angle;
}

bool ObjectTracker::in_view(const Track& t) const {
  // Some of its box still inside the sensor's wedge and range. An established track (measured in
  // at least as many frames as the confirmation window) is still in view in the image's columns
  // left of the wedge, which have no depth: it coasts there on its velocity. (Letting every track
  // coast there was measured: a 4-hit ghost beside the crossing car coasted 5 frames more,
  // crossing's tracks.false_tracks_per_frame 0.10 -> 0.15; the velocity's heading known to 10 deg
  // as the test ends a slow car's coasting within two frames, its uncertainty growing.)
  const bool established = t.hits >= config_.confirm_window;
  const double tan_left = established ? std::min(view_.tan_image_left, view_.tan_left) : view_.tan_left;
  for (const Eigen::Vector2d& c : t.corners()) {
    if (c.y() <= 0.1 || c.norm() > view_.max_range_m + 5.0) continue;
    const double tan = c.x() / c.y();
    if (tan >= tan_left && tan <= view_.tan_right) return true;
  }
  return false;
}

void ObjectTracker::predict(Track& t, const grid::Odometry& odometry) const {
  // A new track's velocity modes (objects.birth_modes) are merged into one Gaussian once it is
  // confirm_window frames old; until then they are weighed, not mixed.
  if (t.birth_modes && t.age + 1 >= config_.confirm_window) {
    combine(t);
    MotionHypothesis merged{t.state, t.covariance, t.hypotheses.front().noise, 1.0, t.hypotheses.front().zero_acceleration};
    t.hypotheses = {std::move(merged)};
    t.birth_modes = false;
  }
  // IMM mixing: each model starts from the mixture of all, weighted by the chance it came from each.
  const std::size_t models = t.hypotheses.size();
  if (models > 1 && !t.birth_modes) {
    const double stay = 1.0 - config_.imm_switch_per_frame, move = config_.imm_switch_per_frame / static_cast<double>(models - 1);
    std::vector<MotionHypothesis> mixed = t.hypotheses;
    for (std::size_t j = 0; j < models; ++j) {
      double c = 0;
      for (std::size_t i = 0; i < models; ++i) c += (i == j ? stay : move) * t.hypotheses[i].probability;
      mixed[j].state.setZero();
      for (std::size_t i = 0; i < models; ++i)
        mixed[j].state += (i == j ? stay : move) * t.hypotheses[i].probability / c * t.hypotheses[i].state;
      mixed[j].covariance.setZero();
      for (std::size_t i = 0; i < models; ++i) {
        const Eigen::VectorXd d = t.hypotheses[i].state - mixed[j].state;
        mixed[j].covariance +=
            (i == j ? stay : move) * t.hypotheses[i].probability / c * (t.hypotheses[i].covariance + d * d.transpose());
      }
      mixed[j].probability = c;
    }
    t.hypotheses = std::move(mixed);
  }

  const int n = static_cast<int>(t.state.size()) - 2;  // the motion part; the extents follow
  const double dt = odometry.dt_s;
  const grid::RigidMotion2 m = grid::ego_motion(odometry);
  Eigen::Matrix2d r;
  r << m.cos_psi, m.sin_psi, -m.sin_psi, m.cos_psi;
  Eigen::MatrixXd j = Eigen::MatrixXd::Identity(n + 2, n + 2);
  for (int k = 0; k < n; k += 2) j.block<2, 2>(k, k) = r;
  const Eigen::Matrix2d i2 = Eigen::Matrix2d::Identity();
  for (MotionHypothesis& h : t.hypotheses) {
    // Motion over dt in the old ego frame (white-noise acceleration or jerk, per axis) ...
    Eigen::MatrixXd f = Eigen::MatrixXd::Identity(n + 2, n + 2), q = Eigen::MatrixXd::Zero(n + 2, n + 2);
    const double s = h.noise * h.noise;
    if (n == 4 || h.zero_acceleration) {
      f.block<2, 2>(0, 2) = dt * i2;
      if (n == 6) f.block<2, 2>(4, 4).setZero();  // constant velocity in the acceleration state
      q.block<2, 2>(0, 0) = s * dt * dt * dt / 3 * i2;
      q.block<2, 2>(0, 2) = q.block<2, 2>(2, 0) = s * dt * dt / 2 * i2;
      q.block<2, 2>(2, 2) = s * dt * i2;
    } else {
      f.block<2, 2>(0, 2) = f.block<2, 2>(2, 4) = dt * i2;
      f.block<2, 2>(0, 4) = 0.5 * dt * dt * i2;
      const double d2 = dt * dt, d3 = d2 * dt, d4 = d3 * dt, d5 = d4 * dt;
      q.block<2, 2>(0, 0) = s * d5 / 20 * i2;
      q.block<2, 2>(0, 2) = q.block<2, 2>(2, 0) = s * d4 / 8 * i2;
      q.block<2, 2>(0, 4) = q.block<2, 2>(4, 0) = s * d3 / 6 * i2;
      q.block<2, 2>(2, 2) = s * d3 / 3 * i2;
      q.block<2, 2>(2, 4) = q.block<2, 2>(4, 2) = s * d2 / 2 * i2;
      q.block<2, 2>(4, 4) = s * dt * i2;
    }
    q.bottomRightCorner<2, 2>() =
        config_.extent_diffusion_m_per_sqrt_s * config_.extent_diffusion_m_per_sqrt_s * dt * Eigen::Matrix2d::Identity();
    h.state = f * h.state;
    h.covariance = f * h.covariance * f.transpose() + q;
    // ... then into the new ego frame: positions by the rigid motion, vectors by its rotation.
    double x = 0, z = 0;
    m.apply_point(h.state(0), h.state(1), x, z);
    h.state(0) = x, h.state(1) = z;
    for (int k = 2; k < n; k += 2) {
      m.apply_vector(h.state(k), h.state(k + 1), x, z);
      h.state(k) = x, h.state(k + 1) = z;
    }
    h.covariance = j * h.covariance * j.transpose();
  }
  combine(t);
  t.axis_angle_rad = wrap_pi(t.axis_angle_rad - std::atan2(m.sin_psi, m.cos_psi));
  ++t.age;
}

namespace {

// The measurement a cluster gives a track whose axes are set: one row per end seen,
// a_i . p -+ L_i / 2 = the end; an axis with neither end seen is measured at the middle of its
// cells, uncertain by half the extent.
struct EndRows {
  Eigen::MatrixXd h;
  Eigen::VectorXd z, r;  // values and their variances
  ReferenceMeasurement reference;
};
EndRows end_rows(const Track& t, const Cluster& cells, const SensorView& view, const ObjectConfig& config,
                 const HeadOnFaces& faces = {}, const std::array<bool, 2>& cut_along = {}) {
  EndRows out;
  out.reference = reference_measurement(cells, t.axis_angle_rad, t.extent, view, config, faces, cut_along);
  const ReferenceMeasurement& m = out.reference;
  const int n = static_cast<int>(t.state.size());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(4, n);
  Eigen::VectorXd z(4), r(4);
  int rows = 0;
  for (int i = 0; i < 2; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const Eigen::Vector2d a = axis(t.axis_angle_rad, i);
    const bool lo = m.ends.seen[ui][0], hi = m.ends.seen[ui][1];
    auto row = [&](double value, double half, double variance) {
      h(rows, 0) = a.x(), h(rows, 1) = a.y(), h(rows, n - 2 + i) = half;
      z(rows) = value, r(rows) = variance;
      ++rows;
    };
    if (lo) row(m.box.lo[ui], -0.5, m.end_variance[ui][0]);
    if (hi) row(m.box.hi[ui], 0.5, m.end_variance[ui][1]);
    if (!lo && !hi)
      row(0.5 * (m.box.lo[ui] + m.box.hi[ui]), 0.0,
          0.25 * (m.end_variance[ui][0] + m.end_variance[ui][1]) + 0.25 * t.extent[ui] * t.extent[ui]);
  }
  out.h = h.topRows(rows);
  out.z = z.head(rows);
  out.r = r.head(rows);
  return out;
}

// The Kalman update of a state and its covariance with the end rows (Joseph form); returns the
// measurement's log likelihood (up to a constant), which weighs IMM's hypotheses.
double correct(Eigen::VectorXd& x, Eigen::MatrixXd& p, const EndRows& e) {
  const auto n = x.size(), rows = e.z.size();
  const Eigen::MatrixXd rr = e.r.asDiagonal();
  const Eigen::VectorXd innovation = e.z - e.h * x;
  const auto ldlt = (e.h * p * e.h.transpose() + rr).ldlt();
  const Eigen::MatrixXd k = p * e.h.transpose() * ldlt.solve(Eigen::MatrixXd::Identity(rows, rows));
  x += k * innovation;
  const Eigen::MatrixXd ikh = Eigen::MatrixXd::Identity(n, n) - k * e.h;
  p = ikh * p * ikh.transpose() + k * rr * k.transpose();
  return -0.5 * (innovation.dot(ldlt.solve(innovation)) + ldlt.vectorD().array().log().sum());
}

// The chi-square gate for `dof` degrees of freedom at the tail probability that `gate_2dof` has
// at two (where the tail is exp(-x/2)): Wilson-Hilferty, with the normal quantile of
// Abramowitz-Stegun 26.2.23; close enough for a gate.
double gate_for(double gate_2dof, int dof) {
  const double p = std::exp(-0.5 * gate_2dof);
  const double t = std::sqrt(-2.0 * std::log(p));
  const double zq = t - (2.515517 + 0.802853 * t + 0.010328 * t * t) /
                            (1 + 1.432788 * t + 0.189269 * t * t + 0.001308 * t * t * t);
  const double k = dof, c = 2.0 / (9.0 * k);
  return k * std::pow(1 - c + zq * std::sqrt(c), 3);
}

}  // namespace

void ObjectTracker::update(Track& t, const Cluster& cells, double fit_angle, const std::array<bool, 2>& cut_along) const {
  turn_axes(t, axis_angle_for(t, fit_angle), turn_extent_noise(t));
  // A face's end, and a still face's lower noise, only once the axes follow a known heading: along
  // an L-shape axis of a young track the ranked end moved the box off the car (docs/tracks.md, "A
  // face's end").
  HeadOnFaces faces;
  if (heading_known(t)) faces = {true, wide_face_sigma_px(t)};
  const EndRows e = end_rows(t, cells, view_, config_, faces, cut_along);
  const int n = static_cast<int>(t.state.size());
  // Each hypothesis's Kalman update, and its likelihood of the measurement (IMM's model probabilities).
  std::vector<double> log_likelihood;
  for (MotionHypothesis& hyp : t.hypotheses) log_likelihood.push_back(correct(hyp.state, hyp.covariance, e));
  if (t.hypotheses.size() > 1) {
    const double top = *std::max_element(log_likelihood.begin(), log_likelihood.end());
    double total = 0;
    for (std::size_t j = 0; j < t.hypotheses.size(); ++j)
      total += t.hypotheses[j].probability *= std::exp(log_likelihood[j] - top);
    for (MotionHypothesis& hyp : t.hypotheses) hyp.probability = std::max(hyp.probability / total, 1e-6);
  }
  // The view is a lower bound of the object: an extent below the span seen grows to it, and the
  // centre moves by half the growth away from the end seen alone, so that end stays where it was
  // measured (the velocity is not touched: the object did not move, more of it came into view).
  for (int i = 0; i < 2; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double growth = (e.reference.box.hi[ui] - e.reference.box.lo[ui]) - t.hypotheses.front().state(n - 2 + i);
    const bool lo = e.reference.ends.seen[ui][0], hi = e.reference.ends.seen[ui][1];
    if (growth <= 0 || lo == hi) continue;
    for (MotionHypothesis& hyp : t.hypotheses) {
      hyp.state(n - 2 + i) += growth;
      hyp.state.head<2>() += (lo ? 0.5 : -0.5) * growth * axis(t.axis_angle_rad, i);
    }
  }
  combine(t);
  ++t.hits;
  t.misses = 0;
  if (t.status == TrackStatus::kCoasting || (t.status == TrackStatus::kTentative && t.hits >= config_.confirm_hits))
    t.status = TrackStatus::kConfirmed;
}

Track ObjectTracker::start(const Cluster& cells, double fit_angle, double ego_speed_mps) const {
  Track t;
  t.axis_angle_rad = fit_angle;
  const Box box = box_at(cells, fit_angle, config_.end_support_cells, config_.cell_m);
  const int motion = motion_size(config_.motion), n = motion + 2;
  t.state = Eigen::VectorXd::Zero(n);
  t.state.head<2>() = box.centre();
  t.state.tail<2>() = Eigen::Vector2d(box.span()[0], box.span()[1]);
  t.extent = box.span();
  t.covariance = Eigen::MatrixXd::Zero(n, n);
  // The centre and the extents from the ends seen, as every later frame measures them: a Kalman
  // update of a centre known to no better than kFreeCentre_m and extents of the span seen (a lower
  // bound, init_extent_sigma_m). So an end seen alone is known to its stereo noise and the centre
  // lies half the extent behind it, uncertain with the extent: a later view of the same end moves
  // the track by the object's motion, not by half the change of an extent it never measured.
  // (Centre and extents independent, the second frame's displacement of a seen end was split
  // between velocity and extent: the ideal sensor's crossing car read 21 km/h at 40.)
  constexpr double kFreeCentre_m = 10.0;
  t.covariance.block<2, 2>(0, 0) = kFreeCentre_m * kFreeCentre_m * Eigen::Matrix2d::Identity();
  t.covariance.bottomRightCorner<2, 2>() = config_.init_extent_sigma_m * config_.init_extent_sigma_m * Eigen::Matrix2d::Identity();
  correct(t.state, t.covariance, end_rows(t, cells, view_, config_));
  t.covariance.block<2, 2>(2, 2) = config_.init_speed_sigma_mps * config_.init_speed_sigma_mps * Eigen::Matrix2d::Identity();
  // Broader along the ego's axis (+z) with the ego's speed: the traffic on its road.
  const double along = config_.init_speed_ego_factor * ego_speed_mps;
  t.covariance(3, 3) += along * along;
  if (motion == 6)
    t.covariance.block<2, 2>(4, 4) = config_.init_accel_sigma_mps2 * config_.init_accel_sigma_mps2 * Eigen::Matrix2d::Identity();
  // The hypotheses: one per motion model, from the same start.
  std::vector<double> noises;
  bool first_zero_acceleration = false;
  switch (config_.motion) {
    case MotionModel::kConstantVelocity: noises = {config_.accel_sigma_mps2}; break;
    case MotionModel::kConstantAcceleration: noises = {config_.jerk_sigma_mps3}; break;
    case MotionModel::kInteracting:
      noises = {config_.imm_steady_accel_sigma_mps2, config_.imm_manoeuvre_accel_sigma_mps2};
      break;
    case MotionModel::kInteractingVelocityAcceleration:
      noises = {config_.accel_sigma_mps2, config_.jerk_sigma_mps3};
      first_zero_acceleration = true;
      break;
  }
  for (std::size_t i = 0; i < noises.size(); ++i) {
    MotionHypothesis h{t.state, t.covariance, noises[i], 1.0 / static_cast<double>(noises.size())};
    h.zero_acceleration = i == 0 && first_zero_acceleration;
    if (h.zero_acceleration) h.covariance.block<2, 2>(4, 4).setZero(), h.covariance.block<2, 4>(4, 0).setZero(),
                             h.covariance.block<4, 2>(0, 4).setZero();
    t.hypotheses.push_back(std::move(h));
  }
  if (config_.birth_modes && noises.size() == 1) {
    // The velocity modes (ego axes: the ego drives along +z): with the ego and against it, narrow,
    // beside the broad prior at rest; none while the ego is slower than their sigma. (A narrow mode
    // at rest was measured: its first views explain a crossing car for several frames,
    // crossing_ideal's track.speed_mae_all_kmh 0.43 -> 1.34, docs/tracks.md.)
    if (ego_speed_mps > config_.init_mode_sigma_mps) {
      const MotionHypothesis broad = t.hypotheses.front();
      t.hypotheses.front().probability = 1.0 / 3.0;
      for (const double vz : {ego_speed_mps, -ego_speed_mps}) {
        MotionHypothesis h = broad;
        h.state(2) = 0.0, h.state(3) = vz;
        h.covariance.block<2, 2>(2, 2) = config_.init_mode_sigma_mps * config_.init_mode_sigma_mps * Eigen::Matrix2d::Identity();
        h.probability = 1.0 / 3.0;
        t.hypotheses.push_back(std::move(h));
      }
      t.birth_modes = true;
    }
  }
  combine(t);
  t.hits = 1;
  if (t.hits >= config_.confirm_hits) t.status = TrackStatus::kConfirmed;
  return t;
}

bool ObjectTracker::on_the_same_vehicle(const Track& t, const Track& kept) const {
  // Measured this frame, both: a coasting track may have lost its object, and the other be the one
  // that sees it.
  if (!t.reported() || !kept.reported() || t.misses > 0 || kept.misses > 0) return false;
  // The smaller box goes (as small, the later born): it holds less of the vehicle. Keeping the one
  // measured more often instead was measured: on SUMO's cross (seed 1) a fragment's box two hits
  // older dropped the car's own, and the car's fragments started tracks for 60 frames (docs/tracks.md).
  const double area = t.extent[0] * t.extent[1], kept_area = kept.extent[0] * kept.extent[1];
  if (area > kept_area || (area == kept_area && t.id < kept.id)) return false;
  const auto moving_alike = [&] {
    const Eigen::Vector2d dv = t.velocity() - kept.velocity();
    const Eigen::Matrix2d s = t.covariance.block<2, 2>(2, 2) + kept.covariance.block<2, 2>(2, 2);
    return dv.dot(s.ldlt().solve(dv)) <= config_.gate_chi2;
  };
  const double margin = config_.merge_margin_m;
  // Inside a vehicle's box: at least face_min_width_m along both axes (a walker's, or a face seen
  // alone, is narrower along one) and no wider than the widest road vehicle (a wider box is two
  // vehicles the reconstruction joined, side by side: on A10KW that dropped a car's own track,
  // IDF1 0.84 -> 0.78 by median).
  if (vehicle_wide(std::min(kept.extent[0], kept.extent[1])) && inside_box(kept, t.position(), margin)) return moving_alike();
  // On its face's step: a young track only (two walkers passing each other read as one
  // vehicle-wide face for a frame: pedestrians_passing with camera noise), both faces vehicle-wide.
  if (t.hits >= config_.confirm_window || !vehicle_wide(width_across_ray(t)) || !vehicle_wide(width_across_ray(kept)))
    return false;
  const double step = config_.face_step_m;
  if (step <= 0 || (!inside_box_or_its_smear(kept, t.position(), margin, step, true) &&
                    !inside_box_or_its_smear(kept, t.position(), margin, step, false)))
    return false;
  return moving_alike();
}

void ObjectTracker::merge_vehicle_tracks() {
  if (!config_.merge_vehicle_tracks) return;
  std::vector<char> dropped(tracks_.size(), 0);
  for (std::size_t a = 0; a < tracks_.size(); ++a)
    for (std::size_t b = 0; b < tracks_.size() && !dropped[a]; ++b) {
      if (b == a || dropped[b] || !on_the_same_vehicle(tracks_[a], tracks_[b])) continue;
      dropped[a] = 1;
      // The kept box goes on under the identity measured longer: the object's track, not a new one.
      Track& kept = tracks_[b];
      const Track& gone = tracks_[a];
      if (gone.hits > kept.hits) kept.id = gone.id, kept.hits = gone.hits, kept.age = std::max(kept.age, gone.age);
    }
  std::vector<Track> alive;
  for (std::size_t t = 0; t < tracks_.size(); ++t)
    if (!dropped[t]) alive.push_back(std::move(tracks_[t]));
  tracks_ = std::move(alive);
}

const std::vector<Track>& ObjectTracker::step(const std::vector<Cluster>& clusters, const grid::Odometry& odometry) {
  const double dt_s = odometry.dt_s;
  for (Track& t : tracks_) {
    predict(t, odometry);
    t.measurement = -1;
  }

  // Fragments: a cluster mostly inside a confirmed track's box (grown by the margin, and reached by
  // its cells' smear along their rays) belongs to the track that holds most of it; the clusters of
  // one track are one measurement.
  std::vector<int> usable;
  for (std::size_t k = 0; k < clusters.size(); ++k)
    if (static_cast<int>(clusters[k].size()) >= config_.min_cluster_cells) usable.push_back(static_cast<int>(k));
  // A box that holds the cluster itself comes first: the smear only decides where no box does (a
  // car in front of another on the same ray is within the farther one's smear at range).
  std::vector<int> owner(clusters.size(), -1);
  // Per track, once a frame: whether its box takes the smear, and the azimuths its grown box covers.
  // And whether it takes the cells behind its face (objects.face_step_m).
  std::vector<char> takes(tracks_.size(), 0), steps(tracks_.size(), 0);
  std::vector<std::pair<double, double>> box_span(tracks_.size());
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    takes[t] = tracks_[t].reported() && takes_smear(tracks_[t]);
    steps[t] = tracks_[t].reported() && takes_step(tracks_[t]);
    if (takes[t] || steps[t]) box_span[t] = azimuth_span(tracks_[t], config_.merge_margin_m);
  }
  for (const int k : usable) {
    const Cluster& cluster = clusters[static_cast<std::size_t>(k)];
    int best = -1, best_inside = 0, best_smeared = -1, best_with_smear = 0, best_stepped = -1, best_with_step = 0;
    const auto [centre, radius] = bounding_circle(cluster);
    double span_lo = kInf, span_hi = -kInf;  // the cluster's azimuths, as x / z
    for (const CellPoint& c : cluster) {
      const double tan = c.xz.x() / std::max(c.xz.y(), 1e-3);
      span_lo = std::min(span_lo, tan), span_hi = std::max(span_hi, tan);
    }
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      const Track& track = tracks_[t];
      if (!track.reported()) continue;
      const double reach = 0.5 * std::hypot(track.extent[0], track.extent[1]) + config_.merge_margin_m;
      const double gap = (centre - track.position()).norm();
      // No cell can be inside: too far, or reachable by the smear alone (its farthest cell's at
      // most), which moves cells away from the camera, while the box is not beyond the cluster; or
      // by the face's step, which moves them towards it, while the box is not nearer.
      bool smear = takes[t], step = steps[t];
      if (gap > reach + radius) {
        const double box_range = track.position().norm(), range = centre.norm();
        smear = smear && gap <= reach + radius + smear_reach_m(centre + Eigen::Vector2d(0.0, radius)) &&
                box_range + reach + radius >= range;
        step = step && gap <= reach + radius + config_.face_step_m && range + radius >= box_range - reach;
        if (!smear && !step) continue;
      }
      // A cell's smear stays on its ray, as does the step: none reaches a box whose azimuths the cluster's miss.
      if (smear || step) {
        const bool on_rays = box_span[t].first <= span_hi && span_lo <= box_span[t].second;
        smear = smear && on_rays, step = step && on_rays;
      }
      int inside = 0, with_smear = 0, with_step = 0;
      for (const CellPoint& c : cluster) {
        const bool in = inside_box(track, c.xz, config_.merge_margin_m);
        const bool smeared = in || (smear && inside_box_or_its_smear(track, c.xz, config_.merge_margin_m, smear_reach_m(c.xz)));
        inside += in;
        with_smear += smeared;
        with_step += smeared || (step && inside_box_or_its_smear(track, c.xz, config_.merge_margin_m, config_.face_step_m, false));
      }
      if (inside > best_inside) best = static_cast<int>(t), best_inside = inside;
      if (with_smear > best_with_smear) best_smeared = static_cast<int>(t), best_with_smear = with_smear;
      if (with_step > best_with_step) best_stepped = static_cast<int>(t), best_with_step = with_step;
    }
    const double needed = config_.merge_fraction * static_cast<double>(cluster.size());
    if (best >= 0 && best_inside >= needed) owner[static_cast<std::size_t>(k)] = best;
    else if (best_smeared >= 0 && best_with_smear >= needed) owner[static_cast<std::size_t>(k)] = best_smeared;
    else if (best_stepped >= 0 && best_with_step >= needed) owner[static_cast<std::size_t>(k)] = best_stepped;
  }
  std::vector<Measurement> measurements;
  std::vector<int> group_of_track(tracks_.size(), -1);
  for (const int k : usable) {
    const int t = owner[static_cast<std::size_t>(k)];
    int g = t >= 0 ? group_of_track[static_cast<std::size_t>(t)] : -1;
    if (g < 0) {
      g = static_cast<int>(measurements.size());
      measurements.emplace_back();
      if (t >= 0) group_of_track[static_cast<std::size_t>(t)] = g;
    }
    Measurement& m = measurements[static_cast<std::size_t>(g)];
    const Cluster& c = clusters[static_cast<std::size_t>(k)];
    m.cells.insert(m.cells.end(), c.begin(), c.end());
    const bool largest = m.clusters.empty() || c.size() > clusters[static_cast<std::size_t>(m.clusters.front())].size();
    m.clusters.insert(largest ? m.clusters.begin() : m.clusters.end(), k);
  }
  for (Measurement& m : measurements) {
    m.fit_angle = fit_angle_of(m.cells, config_);
    std::tie(m.centre, m.radius) = bounding_circle(m.cells);
  }

  // Global association: Mahalanobis distance of each measurement's seen ends from the track's
  // predicted ones (gated), solved by the Hungarian method.
  std::vector<std::vector<double>> cost(tracks_.size(), std::vector<double>(measurements.size(), kInf));
  // The cells each pair is measured with (an established track's box takes only its own) and their angle.
  struct PairCells {
    Cluster cells;
    double fit_angle = 0;
    std::array<bool, 2> cut_along{};  // ends of its length beyond which the track's cells go on
  };
  std::vector<std::vector<PairCells>> pair_cells(tracks_.size(), std::vector<PairCells>(measurements.size()));
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Track& track = tracks_[t];
    // The farthest its centre can be: the fastest traffic's travel in a frame (the ego's own motion
    // is compensated), plus the margin. (Widening it with each missed frame was measured: on
    // oncoming a coasting track then took clutter, 2 -> 5 id switches on seed 1.)
    const double gate_m = config_.gate_max_m + config_.max_speed_mps * dt_s;
    const double reach = gate_m + 0.5 * std::hypot(track.extent[0], track.extent[1]);
    for (std::size_t k = 0; k < measurements.size(); ++k) {
      const Measurement& m = measurements[k];
      if ((m.centre - track.position()).norm() > reach + m.radius) continue;  // no cell within reach
      auto& [cells, fit_angle, cut_along] = pair_cells[t][k];
      cells = cells_of_track(track, m.cells, &cut_along);
      fit_angle = cells.size() == m.cells.size() ? m.fit_angle : fit_angle_of(cells, config_);
      Track aligned = track;
      turn_axes(aligned, axis_angle_for(track, fit_angle), turn_extent_noise(track));
      const EndRows e = end_rows(aligned, cells, view_, config_, {}, cut_along);
      // Gated twice: the box's centre within gate_max_m, and the ends' Mahalanobis distance.
      if ((e.reference.centre - track.position()).norm() > gate_m) continue;
      const Eigen::VectorXd nu = e.z - e.h * aligned.state;
      const Eigen::MatrixXd s = e.h * aligned.covariance * e.h.transpose() + Eigen::MatrixXd(e.r.asDiagonal());
      const auto ldlt = s.ldlt();
      const double d2 = nu.dot(ldlt.solve(nu));
      if (d2 <= gate_for(config_.gate_chi2, static_cast<int>(nu.size())))
        cost[t][k] = d2 + ldlt.vectorD().array().log().sum();
    }
  }
  const auto pairs = assign(cost);
  std::vector<char> measured(measurements.size(), 0), updated(tracks_.size(), 0);
  std::vector<Measurement> leftovers;  // cells of a taken measurement outside its track's box
  for (const auto& [t, k] : pairs) {
    Track& track = tracks_[static_cast<std::size_t>(t)];
    const Measurement& m = measurements[static_cast<std::size_t>(k)];
    const auto& [cells, fit_angle, cut_along] = pair_cells[static_cast<std::size_t>(t)][static_cast<std::size_t>(k)];
    if (cells.size() < m.cells.size()) {
      Measurement rest;
      std::size_t next = 0;  // the track's cells are a subsequence of the measurement's
      for (const CellPoint& c : m.cells) {
        if (next < cells.size() && cells[next].xz == c.xz) ++next;
        else rest.cells.push_back(c);
      }
      if (static_cast<int>(rest.cells.size()) >= config_.min_cluster_cells) {
        rest.clusters = m.clusters;
        rest.fit_angle = fit_angle_of(rest.cells, config_);
        std::tie(rest.centre, rest.radius) = bounding_circle(rest.cells);
        leftovers.push_back(std::move(rest));
      }
    }
    update(track, cells, fit_angle, cut_along);
    track.measurement = m.clusters.front();
    measured[static_cast<std::size_t>(k)] = 1;
    updated[static_cast<std::size_t>(t)] = 1;
  }
  for (Track& track : tracks_) {
    std::vector<double>& z = track.recent_depths_m;
    z.push_back(track.state(1));
    if (static_cast<int>(z.size()) > config_.face_rate_frames) z.erase(z.begin());
  }
  for (Measurement& rest : leftovers) {
    measurements.push_back(std::move(rest));
    measured.push_back(0);
  }

  // Life cycle: misses coast a confirmed track; too many, a lost confirmation window or leaving the
  // view delete it.
  std::vector<Track> alive;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track& track = tracks_[t];
    if (!updated[t]) {
      ++track.misses;
      if (track.status == TrackStatus::kConfirmed) track.status = TrackStatus::kCoasting;
    }
    const bool window_lost = track.status == TrackStatus::kTentative &&
                             track.hits + std::max(0, config_.confirm_window - 1 - track.age) < config_.confirm_hits;
    if (track.misses > config_.max_misses || window_lost || !in_view(track)) continue;
    alive.push_back(std::move(track));
  }
  tracks_ = std::move(alive);
  merge_vehicle_tracks();

  // New tracks from the measurements no track took, unless they lie inside an established track
  // or are too low to be a road user (objects.min_top_m).
  std::vector<std::size_t> candidates;
  for (std::size_t k = 0; k < measurements.size(); ++k) {
    if (measured[k]) continue;
    const Measurement& m = measurements[k];
    if (highest_m(m.cells) < config_.min_top_m) continue;
    bool inside = false;  // its centroid (the bounding circle's centre) inside an established track, or its smear
    for (const Track& t : tracks_)
      inside = inside || (t.reported() && inside_box_or_its_smear(t, m.centre, config_.merge_margin_m,
                                                                  takes_smear(t) ? smear_reach_m(m.centre) : 0.0));
    if (!inside) candidates.push_back(k);
  }
  // Nearest first, a measurement mostly behind the face of a new vehicle seen end-on
  // (objects.face_step_m) is that vehicle's farther face and joins its birth; the births keep the
  // measurements' order (and so their ids, where none joins).
  struct Birth {
    std::size_t first = 0;  // its first measurement's index: births in that order
    Measurement m;
    Track track;
  };
  std::stable_sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
    return measurements[a].centre.norm() < measurements[b].centre.norm();
  });
  std::vector<Birth> births;
  for (const std::size_t k : candidates) {
    const Measurement& m = measurements[k];
    Birth* joined = nullptr;
    for (Birth& b : births)
      if (!joined && takes_step(b.track) && mostly_behind_face(b.track, m.cells)) joined = &b;
    if (!joined) {
      births.push_back({k, m, start(m.cells, m.fit_angle, odometry.speed_mps)});
      continue;
    }
    joined->first = std::min(joined->first, k);
    joined->m.cells.insert(joined->m.cells.end(), m.cells.begin(), m.cells.end());
    joined->m.clusters.insert(joined->m.clusters.end(), m.clusters.begin(), m.clusters.end());
    joined->m.fit_angle = fit_angle_of(joined->m.cells, config_);
    joined->track = start(joined->m.cells, joined->m.fit_angle, odometry.speed_mps);
  }
  std::stable_sort(births.begin(), births.end(), [](const Birth& a, const Birth& b) { return a.first < b.first; });
  for (Birth& b : births) {
    b.track.id = next_id_++;
    b.track.measurement = b.m.clusters.front();
    tracks_.push_back(std::move(b.track));
  }
  return tracks_;
}

}  // namespace pgt::objects
