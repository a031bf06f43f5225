#include "evaluation/metrics/track_matching.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "evaluation/metrics/metrics.h"
#include "tracker/objects/assignment.h"

namespace pgt::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::vector<std::pair<int, int>> match_tracks(const std::vector<MatchBox>& truth, const std::vector<MatchBox>& tracks,
                                              double gate_m, const std::vector<int>& previous) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> cost(truth.size(), std::vector<double>(tracks.size(), kInf));
  for (std::size_t i = 0; i < truth.size(); ++i)
    for (std::size_t j = 0; j < tracks.size(); ++j) {
      const double d = (truth[i].centre - tracks[j].centre).norm();
      if (d < gate_m || convex_overlap_area(truth[i].corners, tracks[j].corners) > 0) cost[i][j] = d;
    }
  // The previous frame's pairs that are still allowed are kept; their rows and columns leave the
  // assignment.
  std::vector<std::pair<int, int>> pairs;
  std::vector<char> track_kept(tracks.size(), 0);
  for (std::size_t i = 0; i < truth.size() && i < previous.size(); ++i) {
    const int j = previous[i];
    if (j < 0 || static_cast<std::size_t>(j) >= tracks.size() || track_kept[static_cast<std::size_t>(j)]) continue;
    if (cost[i][static_cast<std::size_t>(j)] == kInf) continue;
    pairs.emplace_back(static_cast<int>(i), j);
    track_kept[static_cast<std::size_t>(j)] = 1;
    std::fill(cost[i].begin(), cost[i].end(), kInf);
  }
  for (auto& row : cost)
    for (std::size_t j = 0; j < tracks.size(); ++j)
      if (track_kept[j]) row[j] = kInf;
  for (const auto& pair : objects::assign(cost)) pairs.push_back(pair);
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

void TrackTally::add_frame(const std::vector<Truth>& moving, int false_tracks) {
  ++frames_;
  false_ += false_tracks;
  for (const Truth& t : moving) {
    ++truth_;
    if (t.track_id < 0) {
      ++misses_;
      continue;
    }
    ++matched_;
    distance_sum_ += t.distance_m;
    ++together_[{t.id, t.track_id}];
    const auto last = last_track_.find(t.id);
    if (last != last_track_.end() && last->second != t.track_id) ++switches_;
    last_track_[t.id] = t.track_id;
  }
}

std::map<std::string, double> TrackTally::metrics() const {
  std::map<std::string, double> m;
  const double g = static_cast<double>(truth_);
  m["tracks.mota"] = truth_ ? 1.0 - static_cast<double>(misses_ + false_ + switches_) / g : kNaN;
  m["tracks.motp_m"] = matched_ ? distance_sum_ / static_cast<double>(matched_) : kNaN;
  m["tracks.missed_fraction"] = truth_ ? static_cast<double>(misses_) / g : kNaN;
  m["tracks.false_tracks_per_frame"] = frames_ ? static_cast<double>(false_) / static_cast<double>(frames_) : kNaN;
  m["tracks.id_switches"] = static_cast<double>(switches_);
  // IDF1: the one-to-one pairing of truth and track identities that maximises the frames they were
  // matched together (IDTP); every other truth detection is an IDFN, every other track detection
  // (matched elsewhere, or false) an IDFP.
  std::vector<std::string> truth_ids;
  std::vector<int> track_ids;
  for (const auto& [pair, frames] : together_) {
    if (truth_ids.empty() || truth_ids.back() != pair.first) truth_ids.push_back(pair.first);
    track_ids.push_back(pair.second);
  }
  std::sort(track_ids.begin(), track_ids.end());
  track_ids.erase(std::unique(track_ids.begin(), track_ids.end()), track_ids.end());
  std::vector<std::vector<double>> cost(truth_ids.size(), std::vector<double>(track_ids.size(), std::numeric_limits<double>::infinity()));
  for (const auto& [pair, frames] : together_) {
    const auto i = static_cast<std::size_t>(std::find(truth_ids.begin(), truth_ids.end(), pair.first) - truth_ids.begin());
    const auto j = static_cast<std::size_t>(std::lower_bound(track_ids.begin(), track_ids.end(), pair.second) - track_ids.begin());
    cost[i][j] = -static_cast<double>(frames);
  }
  double idtp = 0;
  for (const auto& [i, j] : objects::assign(cost)) idtp -= cost[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  const double idfn = g - idtp, idfp = static_cast<double>(matched_ + false_) - idtp;
  m["tracks.idf1"] = truth_ ? 2 * idtp / (2 * idtp + idfp + idfn) : kNaN;
  return m;
}

}  // namespace pgt::eval
