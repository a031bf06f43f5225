#include "evaluation/metrics/object_metrics.h"

#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace pgt::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kKmh = 3.6;
constexpr double kSpeedTolerance_kmh = 2.0;
constexpr double kOrientationTolerance_deg = 5.0;
constexpr std::size_t kStayFrames = 10;  // the paper's "10 frames" (0.5 s at 20 Hz)

double angle_difference_deg(double a, double b) {  // |a - b| wrapped to [0, 180]
  const double d = std::fmod(std::abs(a - b), 360.0);
  return d > 180.0 ? 360.0 - d : d;
}

double mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0;
  for (const double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// The first visible index from which `within` holds for kStayFrames visible frames in a row.
std::optional<std::size_t> first_settled(const std::vector<const ObjectFrame*>& vis,
                                         const std::function<bool(const ObjectFrame&)>& within) {
  for (std::size_t k = 0; k + kStayFrames <= vis.size(); ++k) {
    bool stays = true;
    for (std::size_t j = k; j < k + kStayFrames && stays; ++j) stays = within(*vis[j]);
    if (stays) return k;
  }
  return std::nullopt;
}

}  // namespace

ObjectSpeedFigures object_speed_figures(const ObjectSeries& series, double dynamic_speed_mps, Estimate estimate) {
  std::vector<const ObjectFrame*> vis;
  for (const auto& f : series.frames)
    if (f.visible) vis.push_back(&f);
  const bool track = estimate == Estimate::kTrack;
  auto speed_of = [track](const ObjectFrame& f) { return track ? f.track_speed_mps : f.grid_speed_mps; };
  auto orientation_of = [track](const ObjectFrame& f) { return track ? f.track_orientation_deg : f.grid_orientation_deg; };
  auto speed_within = [&](const ObjectFrame& f) {
    return speed_of(f) && std::abs(*speed_of(f) - f.truth_speed_mps) * kKmh < kSpeedTolerance_kmh;
  };
  auto moving = [&](const ObjectFrame& f) { return f.truth_speed_mps > dynamic_speed_mps; };
  auto frames_from_first = [&](std::optional<std::size_t> k) {
    return k ? static_cast<double>(vis[*k]->frame - vis.front()->frame) : kNaN;
  };
  ObjectSpeedFigures out{};

  const auto lag = first_settled(vis, speed_within);
  out.speed_lag_frames = frames_from_first(lag);
  std::vector<double> err, err_cuboid;
  for (std::size_t k = lag.value_or(0); k < vis.size(); ++k) {
    if (speed_of(*vis[k])) err.push_back(std::abs(*speed_of(*vis[k]) - vis[k]->truth_speed_mps) * kKmh);
    if (vis[k]->cuboid_speed_mps) err_cuboid.push_back(std::abs(*vis[k]->cuboid_speed_mps - vis[k]->truth_speed_mps) * kKmh);
  }
  out.speed_mae_kmh = mean(err);
  out.speed_mae_cuboid_kmh = mean(err_cuboid);

  const auto converged = first_settled(vis, [&](const ObjectFrame& f) {
    if (!speed_within(f)) return false;
    return !moving(f) || (orientation_of(f) &&
                          angle_difference_deg(*orientation_of(f), f.truth_orientation_deg) < kOrientationTolerance_deg);
  });
  out.speed_converge_frames = frames_from_first(converged);

  std::vector<double> err_all, orientation_err, orientation_err_converged;
  for (std::size_t k = 0; k < vis.size(); ++k) {
    const ObjectFrame& f = *vis[k];
    if (k >= 1) err_all.push_back(std::abs(speed_of(f).value_or(0.0) - f.truth_speed_mps) * kKmh);
    if (moving(f) && orientation_of(f)) {
      const double e = angle_difference_deg(*orientation_of(f), f.truth_orientation_deg);
      orientation_err.push_back(e);
      if (k >= converged.value_or(0)) orientation_err_converged.push_back(e);
    }
  }
  out.speed_mae_all_kmh = mean(err_all);
  out.orientation_motion_mae_deg = mean(orientation_err);
  out.orientation_mae_converged_deg = mean(orientation_err_converged);
  return out;
}

TrackContinuity track_continuity(const ObjectSeries& series) {
  TrackContinuity out{0, 0};
  int last = -1;
  bool covered_before = false, gap = false;
  for (const ObjectFrame& f : series.frames) {
    if (!f.visible) continue;
    if (f.track_id < 0) {
      gap = covered_before;
      continue;
    }
    if (last >= 0 && f.track_id != last) ++out.id_switches;
    if (gap) ++out.fragments;
    last = f.track_id;
    covered_before = true;
    gap = false;
  }
  return out;
}

}  // namespace pgt::eval
