// The automatic ego's choice (sim/ego_choice.h) on synthetic tracks with an exact answer.
#include "sim/ego_choice.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pgt::sim {
namespace {

constexpr double kEast = 0, kWest = M_PI;

TrackSample vehicle(const std::string& id, double x, double y, double heading, double length = 0, double speed = 10) {
  return {id, true, x, y, heading, length, speed};
}

ViewCone cone() {
  ViewCone v;
  v.half_fov_rad = std::atan(320.0 / 600.0);  // 640 px at 600 px focal: about 28 degrees
  v.range_m = 40;
  return v;
}

TEST(EgoChoice, InViewNeedsAheadWithinRangeAndFieldOfView) {
  const TrackSample camera = vehicle("a", 0, 0, kEast);
  EXPECT_TRUE(in_view(camera, vehicle("b", 20, 0, kEast), cone()));
  EXPECT_TRUE(in_view(camera, vehicle("b", 20, 10, kEast), cone()));     // 26.6 degrees off the axis
  EXPECT_FALSE(in_view(camera, vehicle("b", 20, 12, kEast), cone()));    // 31 degrees
  EXPECT_FALSE(in_view(camera, vehicle("b", -5, 0, kEast), cone()));     // behind
  EXPECT_FALSE(in_view(camera, vehicle("b", 41, 0, kEast), cone()));     // beyond range
  // The box centre counts: a front at 43 m of a 6 m vehicle heading east is centred at 40 m.
  EXPECT_TRUE(in_view(camera, vehicle("b", 43, 0, kEast, 6), cone()));
  // Looking north, an actor to the east is out of view.
  EXPECT_FALSE(in_view(vehicle("a", 0, 0, M_PI / 2), vehicle("b", 20, 0, kEast), cone()));
}

TEST(EgoChoice, MostActorFramesWinsAndTiesGoToTheEarliestDeparture) {
  // Four steps. "watcher" sees "lead" and the walking person each step (2 x 4 = 8; "parked" is in
  // its view too, but standing, so it does not count); "lead" sees the
  // person (4); "runner" drives away west, seeing nobody; "late" appears at step 2 and sees nobody;
  // "quiet" appears at step 1, sees nobody, and ties with runner and late at 0.
  std::vector<TrackStep> steps;
  for (int k = 0; k < 4; ++k) {
    TrackStep s;
    s.time_s = 0.05 * (k + 1);
    const double x = 2.0 * k;
    s.actors.push_back(vehicle("watcher", x, 0, kEast, 4));
    s.actors.push_back(vehicle("lead", x + 15, 0, kEast, 4));
    s.actors.push_back({"walker", false, x + 30, 2, kEast, 0.5, 1.2});
    s.actors.push_back(vehicle("parked", x + 10, -2, M_PI / 2, 4, 0.0));  // in watcher's view, but standing
    s.actors.push_back(vehicle("runner", -50 - 4.0 * k, 0, kWest, 4));
    if (k >= 1) s.actors.push_back(vehicle("quiet", 0, 200, kEast, 4));
    if (k >= 2) s.actors.push_back(vehicle("late", 0, -200, kEast, 4));
    steps.push_back(s);
  }
  const EgoChoice c = choose_ego(steps, cone());
  ASSERT_EQ(c.ranking.size(), 6u) << "vehicles only: the person is never a candidate";
  EXPECT_EQ(c.best().id, "watcher");
  EXPECT_EQ(c.best().actor_frames, 8);
  EXPECT_EQ(c.best().steps_present, 4u);
  EXPECT_EQ(c.ranking[1].id, "lead");
  EXPECT_EQ(c.ranking[1].actor_frames, 4);
  EXPECT_EQ(c.ranking[2].id, "parked");  // 0 (it faces north, at nobody), step 0, listed before runner
  EXPECT_EQ(c.ranking[3].id, "runner");  // 0, step 0
  EXPECT_EQ(c.ranking[4].id, "quiet");   // 0, step 1
  EXPECT_EQ(c.ranking[5].id, "late");    // 0, step 2
  EXPECT_EQ(c.ranking[5].steps_present, 2u);
  EXPECT_DOUBLE_EQ(c.ranking[5].first_time_s, 0.15);
  EXPECT_NEAR(c.span_s, 0.2, 1e-12);
  EXPECT_EQ(describe(c), "watcher (8 moving actor-frames in view over 0.2 s; next best lead with 4)");
}

TEST(EgoChoice, ATieInOneStepGoesToTheFirstListed) {
  std::vector<TrackStep> steps(1);
  steps[0].actors = {vehicle("zeta", 0, 0, kEast), vehicle("alpha", 0, 100, kEast)};
  EXPECT_EQ(choose_ego(steps, cone()).best().id, "zeta") << "the list is in departure order";
}

TEST(EgoChoice, AVehicleThatLeavesStopsCountingThere) {
  // "a" is there at steps 0 and 2 only: a run with it as ego ends when it leaves after step 0.
  std::vector<TrackStep> steps(3);
  for (int k = 0; k < 3; ++k) {
    steps[k].time_s = k;
    if (k != 1) steps[k].actors.push_back(vehicle("a", 0, 0, kEast));
    steps[k].actors.push_back(vehicle("b", 10, 0, kEast));
  }
  const EgoChoice c = choose_ego(steps, cone());
  ASSERT_EQ(c.ranking.size(), 2u);
  EXPECT_EQ(c.best().id, "a");
  EXPECT_EQ(c.best().actor_frames, 1);
  EXPECT_EQ(c.best().steps_present, 1u);
}

TEST(EgoChoice, EachCandidateCountsItsOwnFirstFramesAndLateDeparturesAreNoCandidates) {
  // Ten steps of 1 s. "early" appears at step 0 and sees "lead" in its first 2 steps only (2);
  // "later" appears at step 3 and sees lead in each of its steps (7 in all, 4 in its first 4);
  // "last" appears at step 6, 6 s after the first actor, and sees lead in each of its 4 steps.
  std::vector<TrackStep> steps(10);
  for (int k = 0; k < 10; ++k) {
    steps[k].time_s = k;
    steps[k].actors.push_back(vehicle("lead", 20.0 * k + 15, 0, kEast, 4));
    steps[k].actors.push_back(vehicle("early", k < 2 ? 20.0 * k : -500, 0, kEast, 4));
    if (k >= 3) steps[k].actors.push_back(vehicle("later", 20.0 * k, 0, kEast, 4));
    if (k >= 6) steps[k].actors.push_back(vehicle("last", 20.0 * k + 5, 3, kEast, 4));  // beside, out of later's view
  }
  const EgoChoice whole = choose_ego(steps, cone());
  EXPECT_EQ(whole.best().id, "later");
  EXPECT_EQ(whole.best().actor_frames, 7) << "no window: all its steps";

  EgoSearch search;
  search.window_steps = 4;
  const EgoChoice windowed = choose_ego(steps, cone(), search);
  ASSERT_EQ(windowed.ranking.size(), 4u);
  EXPECT_EQ(windowed.best().id, "later") << "4 in its first 4 steps; last ties with 4 but departs later";
  EXPECT_EQ(windowed.best().actor_frames, 4);
  EXPECT_EQ(windowed.best().steps_present, 7u) << "its steps are still all counted (frames to its end)";
  EXPECT_EQ(windowed.ranking[1].id, "last");
  EXPECT_EQ(windowed.ranking[2].id, "early");
  EXPECT_EQ(windowed.ranking[2].actor_frames, 2);

  search.departure_within_s = 5;
  const EgoChoice within = choose_ego(steps, cone(), search);
  ASSERT_EQ(within.ranking.size(), 3u) << "last appears 6 s after the first actor";
  for (const auto& c : within.ranking) EXPECT_NE(c.id, "last");
  EXPECT_EQ(describe(within),
            "later (4 moving actor-frames in view in its first 4 frames from t=3 s; next best early with 2; of the "
            "vehicles departing within 5 s)");
}

TEST(EgoChoice, NoVehicleNoChoice) {
  EXPECT_TRUE(choose_ego({}, cone()).empty());
  std::vector<TrackStep> steps(1);
  steps[0].actors.push_back({"walker", false, 0, 0, kEast, 0.5});
  EXPECT_TRUE(choose_ego(steps, cone()).empty());
  EXPECT_EQ(describe(choose_ego(steps, cone())), "");
}

}  // namespace
}  // namespace pgt::sim
