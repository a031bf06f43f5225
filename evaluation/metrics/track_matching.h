#pragma once
// Truth against object tracks (docs/outputs.md, "Track metrics"): which reported track stands for
// which actor in a frame, and the run's CLEAR MOT (Bernardin and Stiefelhagen, 2008) and IDF1
// (Ristani et al., 2016) figures over the moving truth objects. Pure: plain boxes in, numbers out.
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace pgt::eval {

struct MatchBox {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> corners;  // bird's-eye outline
};

// One frame: truth boxes against track boxes. A pair is allowed when the centres are within gate_m
// or the boxes overlap. As CLEAR MOT prescribes (Bernardin and Stiefelhagen 2008, 2.1.2), a truth's
// track of the previous frame (`previous[truth]`, an index into `tracks`, -1: none; empty: no
// previous frame) stays its match while that pair is allowed, even when another track has come
// closer: a second track on one object is a false track, not a switch. The rest is solved globally
// (Hungarian) on centre distance. (truth, track) pairs, by truth.
std::vector<std::pair<int, int>> match_tracks(const std::vector<MatchBox>& truth, const std::vector<MatchBox>& tracks,
                                              double gate_m, const std::vector<int>& previous = {});

// The run's tally over the frames, for the moving truth objects the camera sees.
class TrackTally {
 public:
  // One frame: every visible moving truth object with the id of its matched track (-1: none) and
  // the centre distance; `false_tracks` the reported moving tracks matched to no actor.
  struct Truth {
    std::string id;
    int track_id = -1;
    double distance_m = 0;
  };
  void add_frame(const std::vector<Truth>& moving, int false_tracks);

  // tracks.{mota, motp_m, idf1, false_tracks_per_frame, missed_fraction, id_switches}: NaN where
  // there was no moving truth object.
  std::map<std::string, double> metrics() const;

 private:
  long frames_ = 0, truth_ = 0, misses_ = 0, false_ = 0, switches_ = 0, matched_ = 0;
  double distance_sum_ = 0;
  std::map<std::string, int> last_track_;                   // truth id -> last matched track
  std::map<std::pair<std::string, int>, long> together_;   // (truth id, track id) -> frames matched
};

}  // namespace pgt::eval
