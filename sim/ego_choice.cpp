#include "sim/ego_choice.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace pgt::sim {

bool ViewCone::valid() const {
  return std::isfinite(half_fov_rad) && half_fov_rad > 0 && half_fov_rad < M_PI / 2 && std::isfinite(range_m) &&
         range_m > 0;
}

bool in_view(const TrackSample& camera, const TrackSample& other, const ViewCone& view) {
  const double cx = other.front_x - 0.5 * other.length_m * std::cos(other.heading_rad);
  const double cy = other.front_y - 0.5 * other.length_m * std::sin(other.heading_rad);
  const double dx = cx - camera.front_x, dy = cy - camera.front_y;
  const double c = std::cos(camera.heading_rad), s = std::sin(camera.heading_rad);
  const double forward = dx * c + dy * s;
  const double left = -dx * s + dy * c;
  if (!(forward > 0) || forward > view.range_m) return false;
  return std::abs(left) <= forward * std::tan(view.half_fov_rad);
}

EgoChoice choose_ego(const std::vector<TrackStep>& steps, const ViewCone& view, const EgoSearch& search) {
  EgoChoice choice;
  choice.search = search;
  if (steps.empty()) return choice;
  // Each step stands for the interval before it: n steps of dt cover n * dt.
  const double dt = steps.size() > 1 ? steps[1].time_s - steps[0].time_s : 0;
  choice.span_s = steps.back().time_s - steps.front().time_s + dt;
  std::map<std::string, EgoCandidate> by_id;
  std::map<std::string, bool> gone;  // left once: later steps do not count (the real run stops there)
  double first_actor_s = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const auto& actors = steps[k].actors;
    if (!actors.empty() && std::isnan(first_actor_s)) first_actor_s = steps[k].time_s;
    for (std::size_t i = 0; i < actors.size(); ++i) {
      const TrackSample& camera = actors[i];
      if (!camera.vehicle) continue;
      if (!by_id.count(camera.id) && steps[k].time_s - first_actor_s > search.departure_within_s + 1e-9) continue;
      auto [it, fresh] = by_id.try_emplace(camera.id);
      EgoCandidate& c = it->second;
      if (fresh) c.id = camera.id, c.first_step = k, c.first_index = i, c.first_time_s = steps[k].time_s;
      if (gone[camera.id]) continue;
      if (!fresh && c.first_step + c.steps_present != k) {  // absent in between: the run would have ended
        gone[camera.id] = true;
        continue;
      }
      ++c.steps_present;
      c.last_time_s = steps[k].time_s;
      if (c.steps_present > search.window_steps) continue;  // beyond the run's frames
      for (const TrackSample& other : actors) {
        if (&other != &camera && other.id != camera.id && other.speed_mps > view.min_speed_mps &&
            in_view(camera, other, view))
          ++c.actor_frames;
      }
    }
  }
  for (auto& [id, c] : by_id) choice.ranking.push_back(c);
  std::sort(choice.ranking.begin(), choice.ranking.end(), [](const EgoCandidate& a, const EgoCandidate& b) {
    if (a.actor_frames != b.actor_frames) return a.actor_frames > b.actor_frames;
    if (a.first_step != b.first_step) return a.first_step < b.first_step;
    return a.first_index < b.first_index;
  });
  return choice;
}

std::string describe(const EgoChoice& choice) {
  if (choice.empty()) return {};
  std::ostringstream s;
  s.precision(4);
  const EgoCandidate& b = choice.best();
  const bool windowed = choice.search.window_steps != SIZE_MAX;
  s << b.id << " (" << b.actor_frames << " moving actor-frames in view ";
  if (windowed) s << "in its first " << choice.search.window_steps << " frames from t=" << b.first_time_s << " s; ";
  else s << "over " << choice.span_s << " s; ";
  if (choice.ranking.size() > 1) s << "next best " << choice.ranking[1].id << " with " << choice.ranking[1].actor_frames;
  else s << "the only vehicle";
  if (windowed && std::isfinite(choice.search.departure_within_s))
    s << "; of the vehicles departing within " << choice.search.departure_within_s << " s";
  s << ")";
  return s.str();
}

}  // namespace pgt::sim
