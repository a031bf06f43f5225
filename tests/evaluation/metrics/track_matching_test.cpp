#include "evaluation/metrics/track_matching.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pgt::eval {
namespace {

MatchBox box(double x, double z, double half = 1.0) {
  return {{x, z}, {{x + half, z + half}, {x - half, z + half}, {x - half, z - half}, {x + half, z - half}}};
}

TEST(MatchTracks, GlobalNotGreedyAndGated) {
  // Truth 0 at 0, truth 1 at 2.2; tracks at 1.1 and 3.3 (2 x 2 m boxes). Greedy gives truth 0 the
  // track at 1.1 (1.1 m) and leaves truth 1 with 3.3 (1.1 m): the same here; move track 0 to 1.0
  // so greedy's truth 1 -> track 0 (1.2) would leave truth 0 with track 1 (3.3, gated out).
  const std::vector<MatchBox> truth = {box(0, 10), box(2.2, 10)};
  const std::vector<MatchBox> tracks = {box(1.0, 10, 0.1), box(3.3, 10, 0.1)};
  const auto pairs = match_tracks(truth, tracks, 2.5);
  const std::vector<std::pair<int, int>> want = {{0, 0}, {1, 1}};
  EXPECT_EQ(pairs, want);
  // Far apart and not overlapping: no pair.
  EXPECT_TRUE(match_tracks({box(0, 10)}, {box(0, 20)}, 2.5).empty());
  // Overlapping boxes pair beyond the gate (a long truck whose track centre lies off its centre).
  EXPECT_EQ(match_tracks({box(0, 10, 3.0)}, {box(0, 12.9, 0.5)}, 2.5).size(), 1u);
}

TEST(MatchTracks, KeepsThePreviousFramesPairWhileItHolds) {
  // Track 0 matched the truth last frame; track 1 has come closer. CLEAR MOT keeps track 0 ...
  const std::vector<MatchBox> truth = {box(0, 10)};
  const std::vector<MatchBox> tracks = {box(1.5, 10, 0.5), box(0.2, 10, 0.5)};
  EXPECT_EQ(match_tracks(truth, tracks, 2.5), (std::vector<std::pair<int, int>>{{0, 1}}));
  EXPECT_EQ(match_tracks(truth, tracks, 2.5, {0}), (std::vector<std::pair<int, int>>{{0, 0}}));
  // ... until the pair is no longer allowed (beyond the gate, no overlap): then the closest.
  const std::vector<MatchBox> gone = {box(4.0, 10, 0.5), box(0.2, 10, 0.5)};
  EXPECT_EQ(match_tracks(truth, gone, 2.5, {0}), (std::vector<std::pair<int, int>>{{0, 1}}));
  // A kept track is not offered to another truth; the others are solved globally.
  const std::vector<MatchBox> two = {box(0, 10), box(1.6, 10)};
  EXPECT_EQ(match_tracks(two, tracks, 2.5, {0, -1}), (std::vector<std::pair<int, int>>{{0, 0}, {1, 1}}));
}

TEST(TrackTally, ClearMotAndIdf1OnAKnownSequence) {
  // Ten frames of car "a": track 1 in frames 0-5, missed in 6, track 2 in 7-9 (one switch).
  // Car "b" tracked by 3 throughout, at 0.5 m. One false track in frames 0 and 1.
  TrackTally tally;
  for (int k = 0; k < 10; ++k) {
    const int a = k <= 5 ? 1 : (k == 6 ? -1 : 2);
    tally.add_frame({{"a", a, 0.2}, {"b", 3, 0.5}}, k < 2 ? 1 : 0);
  }
  const auto m = tally.metrics();
  // 20 truth detections: 1 miss, 2 false, 1 switch.
  EXPECT_NEAR(m.at("tracks.mota"), 1.0 - 4.0 / 20, 1e-12);
  EXPECT_NEAR(m.at("tracks.missed_fraction"), 1.0 / 20, 1e-12);
  EXPECT_NEAR(m.at("tracks.false_tracks_per_frame"), 0.2, 1e-12);
  EXPECT_NEAR(m.at("tracks.motp_m"), (9 * 0.2 + 10 * 0.5) / 19, 1e-12);
  EXPECT_EQ(m.at("tracks.id_switches"), 1);
  // Identities: a <-> 1 (6 frames), b <-> 3 (10): IDTP 16; IDFN 20 - 16; IDFP (19 + 2) - 16.
  EXPECT_NEAR(m.at("tracks.idf1"), 2.0 * 16 / (2.0 * 16 + 5 + 4), 1e-12);
}

TEST(TrackTally, NoMovingTruthIsNaN) {
  TrackTally tally;
  tally.add_frame({}, 1);
  const auto m = tally.metrics();
  EXPECT_TRUE(std::isnan(m.at("tracks.mota")));
  EXPECT_TRUE(std::isnan(m.at("tracks.idf1")));
  EXPECT_EQ(m.at("tracks.false_tracks_per_frame"), 1.0);
}

}  // namespace
}  // namespace pgt::eval
