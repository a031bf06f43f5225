// Runs the real SUMO scenarios through the adapter and compares the frames against the
// scripted state (closed-form) and against rigid-motion physics.
#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "sim/geometry.h"

namespace pgt::sim {
namespace {

const std::filesystem::path kScenarios = std::filesystem::path(PGT_SOURCE_DIR) / "scenarios";

SpeedProfile follow_profile() {
  return {{{0, 5.5556}, {1, 5.5556}, {5, 13.8889}, {10, 13.8889}, {14, 6.9444}, {16, 6.9444}}};
}

SimulationConfig follow_leader() {
  SimulationConfig c;
  c.sumocfg = kScenarios / "follow_leader" / "follow_leader.sumocfg";
  c.ego_id = "ego";
  c.speed_profiles = {{"ego", follow_profile()}, {"leader", follow_profile()}};
  return c;
}

SimulationConfig circular() {
  SimulationConfig c;
  c.sumocfg = kScenarios / "circular_static" / "circular_static.sumocfg";
  c.ego_id = "ego";
  c.speed_profiles = {{"ego", {{{0, 5.5556}}}}};
  c.static_obstacles = {{"pole", "pole", 34.7694, -14.0477, 0, 0.3, 0.3, 2.5}};
  return c;
}

const Actor* find(const Frame& f, const std::string& id) {
  for (const auto& a : f.actors)
    if (a.id == id) return &a;
  return nullptr;
}

// Straight road: the leader is exactly 12 m (front bumper to rear) ahead at the same speed,
// and both follow the scripted profile exactly.
TEST(Simulation, FollowLeaderMatchesTheScriptedState) {
  Simulation sim(follow_leader());
  const SpeedProfile profile = follow_profile();
  for (int i = 0; i < 320; ++i) {
    const Frame f = sim.next();
    ASSERT_EQ(f.index, i);
    const Actor* leader = find(f, "leader");
    ASSERT_NE(leader, nullptr) << "frame " << i;
    EXPECT_EQ(leader->type, ActorType::kVehicle);
    // Rig origin at the front bumper (baseline/2 left); leader centre = 12 m gap + half its length.
    EXPECT_NEAR(leader->centre_ego.y(), 12.0 + 2.25, 1e-6) << "frame " << i;
    EXPECT_NEAR(leader->centre_ego.x(), 0.15, 1e-9);
    EXPECT_NEAR(leader->heading_ego_rad, M_PI / 2, 1e-9);
    EXPECT_NEAR(leader->speed_mps, f.ego.speed_mps, 1e-9);                 // relative speed 0
    EXPECT_NEAR(leader->velocity_ego.y() - f.ego.speed_mps, 0.0, 1e-9);
    EXPECT_NEAR(f.ego.speed_mps, profile.at(f.time_s), 1e-9) << "t " << f.time_s;
    EXPECT_EQ(f.ego.yaw_rate_rps, 0.0);
    EXPECT_EQ(f.odometry.speed_mps, f.ego.speed_mps);  // noise-free by default
  }
}

// Circle: yaw rate v/R within 1%, and a static pole seen from the moving ego obeys the exact
// rigid 2-D motion from (speed, yaw rate) over dt (docs/architecture.md, frames: the physical test).
TEST(Simulation, CircleYawRateAndRigidMotion) {
  const double radius = 35, v_front = 5.5556, half_baseline = 0.15;
  Simulation sim(circular());
  std::optional<Frame> previous;
  int pole_frames = 0;
  for (int i = 0; i < 200; ++i) {
    const Frame f = sim.next();
    EXPECT_NEAR(f.ego.yaw_rate_rps, v_front / radius, 0.01 * v_front / radius) << "frame " << i;
    EXPECT_NEAR(f.ego.speed_mps, v_front - f.ego.yaw_rate_rps * half_baseline, 1e-9);
    const Actor* pole = find(f, "pole");
    ASSERT_NE(pole, nullptr);
    EXPECT_EQ(pole->type, ActorType::kStaticObstacle);
    EXPECT_EQ(pole->speed_mps, 0.0);
    if (std::abs(pole->centre_ego.x()) < 6.4 && pole->centre_ego.y() > 0 && pole->centre_ego.y() < 40) ++pole_frames;
    if (previous) {
      // Ego motion over dt: turn by w*dt along an arc of length v*dt (rig origin's v).
      const double dt = f.time_s - previous->time_s;
      const double w = f.ego.yaw_rate_rps, v = f.ego.speed_mps, dtheta = w * dt;
      const double forward = v * std::sin(dtheta) / w, left = v * (1 - std::cos(dtheta)) / w;
      const Actor* before = find(*previous, "pole");
      Eigen::Vector2d p = before->centre_ego - Eigen::Vector2d(-left, forward);  // translate (x right, z fwd)
      // Rotate into the new axes: the ego turned left by dtheta, so points rotate right.
      const Eigen::Vector2d predicted(std::cos(dtheta) * p.x() + std::sin(dtheta) * p.y(),
                                      -std::sin(dtheta) * p.x() + std::cos(dtheta) * p.y());
      EXPECT_NEAR((predicted - pole->centre_ego).norm(), 0.0, 0.005) << "frame " << i;
    }
    previous = f;
  }
  // In the tracking grid for about 3.5 s (plus the part outside the camera's field of view).
  EXPECT_GE(pole_frames, 65);
  EXPECT_LE(pole_frames, 95);
}

// One of SUMO's own configurations (tools/game, Debian package sumo-tools), with its ego.
SimulationConfig sumo_game(const std::string& name, const std::string& ego) {
  const char* home = std::getenv("SUMO_HOME");
  SimulationConfig c;
  c.sumocfg = std::filesystem::path(home ? home : "/usr/share/sumo") / "tools" / "game" / (name + ".sumocfg");
  c.ego_id = ego;
  return c;
}

// How far the camera stepped off the arc its odometry describes from `before` to `after`, m (the
// arc's chord lies half the turn from the start heading; the slip is the step across it).
double slip_off_odometry_arc(const Frame& before, const Frame& after) {
  const double dtheta = after.odometry.yaw_rate_rps * (after.time_s - before.time_s);
  const double along = before.ego.rig.heading_rad + 0.5 * dtheta;
  return std::abs(-std::sin(along) * (after.ego.rig.x - before.ego.rig.x) + std::cos(along) * (after.ego.rig.y - before.ego.rig.y));
}

// Through a junction: SUMO's game/cross.sumocfg (sumo-tools), whose internal lanes shift by a lane
// over a few polyline vertices. Over each step the camera must move as its odometry says: along the
// arc that the speed and yaw rate describe, from its last pose. Sideways slip is motion no odometry
// reports (it moved the whole scene past the tracker); before the ego's heading followed its motion
// it was 6-16 deg off the direction of travel for 0.3 s here (seed 4), up to 0.24 m a step.
TEST(Simulation, TheCameraMovesAsItsOdometrySaysThroughAJunction) {
  SimulationConfig c = sumo_game("cross", "2_horizontal.0");
  ASSERT_TRUE(std::filesystem::exists(c.sumocfg)) << c.sumocfg << " (Debian package sumo-tools)";
  c.seed = 4;
  Simulation sim(c);
  std::optional<Frame> previous;
  double slip_sum = 0, slip_max = 0, turned = 0;
  int steps = 0;
  for (int i = 0; i < 200; ++i) {
    const Frame f = sim.next();
    if (previous) {
      const double dt = f.time_s - previous->time_s;
      const double w = f.odometry.yaw_rate_rps, dtheta = w * dt;
      EXPECT_NEAR(std::remainder(f.ego.rig.heading_rad - previous->ego.rig.heading_rad - dtheta, 2 * M_PI), 0.0, 1e-9)
          << "frame " << i;
      const double slip = slip_off_odometry_arc(*previous, f);
      slip_sum += slip, slip_max = std::max(slip_max, slip), turned += std::abs(dtheta), ++steps;
    }
    previous = f;
  }
  EXPECT_GT(turned, 0.5);  // it crossed the junction's shift (1.0 rad of turns in all)
  // A kink of the lane's polyline turns the motion within one step: half that turn is the most the
  // arc misses by (0.10 m); before, 0.24 m, and a mean of 8.2 mm a step against 2.0.
  EXPECT_LT(slip_max, 0.15);
  EXPECT_LT(slip_sum / steps, 0.004);
}

// SUMO's own lane change is one step (--lanechange.duration 0, lane_change_s = 0): on
// game/bs3Dosm.sumocfg the ego 4_left.0 moves 3.3 m across in its first step. That is no car's
// motion: the camera keeps its heading (taken as the step's direction it spun 180 deg and back,
// +-27 rad/s), and the run says so.
TEST(Simulation, AnInstantLaneChangeOfTheEgoIsReportedNotTurnedInto) {
  SimulationConfig c = sumo_game("bs3Dosm", "4_left.0");
  ASSERT_TRUE(std::filesystem::exists(c.sumocfg)) << c.sumocfg << " (Debian package sumo-tools)";
  c.lane_change_s = 0;
  Simulation sim(c);
  double largest_turn = 0;
  std::optional<Frame> previous;
  for (int i = 0; i < 20; ++i) {
    const Frame f = sim.next();
    if (previous)
      largest_turn = std::max(largest_turn, std::abs(std::remainder(f.ego.rig.heading_rad - previous->ego.rig.heading_rad, 2 * M_PI)));
    previous = f;
  }
  EXPECT_LT(largest_turn, 1.0 * M_PI / 180.0);
  int jumps = 0;
  for (const WorldEvent& e : sim.events())
    if (e.text.find("jumped 3.3") != std::string::npos && e.text.find("sim.lane_change_s") != std::string::npos) {
      ++jumps;
      EXPECT_EQ(e.frame, 1) << e.text;
    }
  EXPECT_EQ(jumps, 1);
}

// With the bench's lane-change duration (lane_change_s, 5 s) the same lane change is a motion: the
// ego drifts across over 100 steps, its camera pointing where it moves (the odometry's arc), and
// nothing is reported.
TEST(Simulation, TheEgosLaneChangeTakesLaneChangeSeconds) {
  SimulationConfig c = sumo_game("bs3Dosm", "4_left.0");
  ASSERT_TRUE(std::filesystem::exists(c.sumocfg)) << c.sumocfg << " (Debian package sumo-tools)";
  ASSERT_EQ(c.lane_change_s, 5.0);
  Simulation sim(c);
  double largest_slip = 0, slip_sum = 0;
  std::optional<Frame> previous, first;
  for (int i = 0; i < 120; ++i) {
    const Frame f = sim.next();
    if (!first) first = f;
    if (previous) {
      const double slip = slip_off_odometry_arc(*previous, f);
      largest_slip = std::max(largest_slip, slip);
      slip_sum += slip;
    }
    previous = f;
  }
  const double h = first->ego.rig.heading_rad;
  const double across = -std::sin(h) * (previous->ego.rig.x - first->ego.rig.x) + std::cos(h) * (previous->ego.rig.y - first->ego.rig.y);
  EXPECT_GT(std::abs(across), 2.5);  // it did change lanes (3.3 m), ...
  // ... each step along its odometry's arc: with the lane's tangent for heading it slid 0.03 m
  // across in each of the change's 100 steps. The most is 0.05 m, at the step where SUMO moves the
  // car onto its new lane (its position 0.1 m off the path there, its speed 13.5 and 14.3 m/s
  // around the 14.0 before and after): the heading follows that step and turns back.
  EXPECT_LT(largest_slip, 0.06);
  EXPECT_LT(slip_sum / 119, 0.003);
  for (const WorldEvent& e : sim.events()) EXPECT_EQ(e.text.find("jumped"), std::string::npos) << e.text;
}

// SUMO's one-step lane changes move other cars too: on the motorway of game/A10KW.sumocfg some car
// steps 3 m across between two frames with lane_change_s = 0, none with the default.
TEST(Simulation, NoCarJumpsALaneAcrossWithTheBenchsLaneChangeDuration) {
  auto jumps = [](double lane_change_s) {
    SimulationConfig c = sumo_game("A10KW", "");
    c.lane_change_s = lane_change_s;
    Simulation sim(c);
    std::map<std::string, Eigen::Vector2d> last;
    int count = 0;
    for (int i = 0; i < 300; ++i) {
      const Frame f = sim.next();
      std::map<std::string, Eigen::Vector2d> now;
      for (const Actor& a : f.actors) {
        if (a.type == ActorType::kPedestrian) continue;
        now[a.id] = a.centre_world;
        const auto it = last.find(a.id);
        if (it != last.end() && (a.centre_world - it->second).norm() > 1.5 * a.speed_mps * c.dt_s + 0.25) ++count;
      }
      last = std::move(now);
    }
    return count;
  };
  ASSERT_TRUE(std::filesystem::exists(sumo_game("A10KW", "").sumocfg)) << " (Debian package sumo-tools)";
  EXPECT_GT(jumps(0.0), 0);
  EXPECT_EQ(jumps(5.0), 0);
}

// Persons walk at their vType's maxSpeed; the reported speed matches their displacement.
TEST(Simulation, PedestriansWalkAtTheirTrueSpeed) {
  SimulationConfig c;
  c.sumocfg = kScenarios / "pedestrians_passing" / "pedestrians_passing.sumocfg";
  c.ego_id = "ego";
  c.speed_profiles = {{"ego", {{{0, 0}}}}};
  Simulation sim(c);
  std::map<std::string, Eigen::Vector2d> last;
  double closest = 1e9;
  for (int i = 0; i < 200; ++i) {
    const Frame f = sim.next();
    const Actor *east = find(f, "ped_east"), *west = find(f, "ped_west");
    for (const Actor* p : {east, west}) {
      if (!p) continue;
      EXPECT_EQ(p->type, ActorType::kPedestrian);
      if (last.count(p->id)) {
        EXPECT_NEAR(p->speed_mps, 1.3, 1e-9);
        EXPECT_NEAR((p->centre_world - last[p->id]).norm() / 0.05, 1.3, 1e-6) << p->id << " frame " << i;
      }
      last[p->id] = p->centre_world;
    }
    if (east && west) {
      closest = std::min(closest, (east->centre_world - west->centre_world).norm());
      EXPECT_NEAR(east->heading_ego_rad, 0, 1e-9);                     // moving right
      EXPECT_NEAR(std::abs(west->heading_ego_rad), M_PI, 1e-9);        // moving left
    }
  }
  EXPECT_LT(closest, 1.0);  // they pass each other less than 1 m apart
}

std::string dump(const Frame& f) {
  std::ostringstream s;
  s.precision(17);
  s << f.index << ' ' << f.time_s << ' ' << f.ego.rig.x << ' ' << f.ego.rig.y << ' ' << f.odometry.speed_mps << ' '
    << f.odometry.yaw_rate_rps;
  for (const auto& a : f.actors) s << ' ' << a.id << ' ' << a.key << ' ' << a.centre_ego.transpose() << ' ' << a.speed_mps;
  return s.str();
}

TEST(Simulation, SameSeedGivesIdenticalFramesAndSimulationsRunInSequence) {
  SimulationConfig c;
  c.sumocfg = kScenarios / "urban_mixed" / "urban_mixed.sumocfg";
  c.ego_id = "ego";
  c.odometry = {0.1, 0.01, 0, 0};
  c.seed = 5;
  auto run = [&] {
    std::vector<std::string> frames;
    Simulation sim(c);
    for (int i = 0; i < 60; ++i) frames.push_back(dump(sim.next()));
    return frames;
  };
  const auto a = run(), b = run();
  EXPECT_EQ(a, b);
  c.seed = 6;
  EXPECT_NE(run(), a);  // the odometry noise follows the seed
}

TEST(Simulation, KeysAreStableUniqueAndPositive) {
  SimulationConfig c;
  c.sumocfg = kScenarios / "urban_mixed" / "urban_mixed.sumocfg";
  c.ego_id = "ego";
  c.static_obstacles = {{"sign", "sign", 5.2, 28, M_PI / 2, 0.1, 0.7, 2.2}};
  Simulation sim(c);
  std::map<std::string, int> keys;
  std::set<int> seen;
  bool parked = false;
  for (int i = 0; i < 100; ++i) {
    for (const auto& a : sim.next().actors) {
      EXPECT_GT(a.key, 0);
      auto [it, inserted] = keys.emplace(a.id, a.key);
      EXPECT_EQ(it->second, a.key) << a.id;
      if (inserted) {
        EXPECT_TRUE(seen.insert(a.key).second) << a.id;
      }
      if (a.id == "parked") {
        EXPECT_EQ(a.type, ActorType::kParkedVehicle) << "frame " << i;
        parked = true;
      }
    }
  }
  EXPECT_TRUE(parked);
  EXPECT_GE(keys.size(), 8u);
  EXPECT_FALSE(sim.road().lanes.empty());
  EXPECT_TRUE(std::any_of(sim.road().lanes.begin(), sim.road().lanes.end(), [](const auto& l) { return l.is_sidewalk; }));
}

TEST(Simulation, FirstVehicleToDepartIsTheEgoWhenNoneIsGiven) {
  SimulationConfig c = follow_leader();
  c.ego_id.clear();
  Simulation sim(c);
  EXPECT_EQ(sim.ego_id(), "ego");  // first in the route file at t = 0
}

TEST(Simulation, LeavesStdCoutFormatAlone) {
  std::ostringstream before;
  before << 1.23456;
  { Simulation sim(follow_leader()); }
  std::ostringstream after;
  after.copyfmt(std::cout);
  after << 1.23456;
  EXPECT_EQ(after.str(), before.str());
}

// ---- bad input: every one a SimulationError naming the file or id, and the process lives on.

std::string error_of(const SimulationConfig& c, int frames = 1) {
  try {
    Simulation sim(c);
    for (int i = 0; i < frames; ++i) sim.next();
  } catch (const SimulationError& e) {
    return e.what();
  }
  return {};
}

TEST(SimulationErrors, MissingConfig) {
  SimulationConfig c = follow_leader();
  c.sumocfg = kScenarios / "no_such" / "x.sumocfg";
  EXPECT_NE(error_of(c).find("x.sumocfg"), std::string::npos);
}

std::filesystem::path write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::path(PGT_BINARY_DIR) / "test_tmp" / "sim";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

TEST(SimulationErrors, MalformedConfigAndMissingNet) {
  SimulationConfig c = follow_leader();
  c.sumocfg = write_temp("malformed.sumocfg", "<configuration><input><net-file value=\"x.net.xml\"/");
  EXPECT_NE(error_of(c).find("malformed.sumocfg"), std::string::npos);
  c.sumocfg = write_temp("nonet.sumocfg",
                         "<configuration><input><net-file value=\"absent.net.xml\"/></input></configuration>");
  const std::string e = error_of(c);
  EXPECT_NE(e.find("nonet.sumocfg"), std::string::npos) << e;
  EXPECT_NE(e.find("absent.net.xml"), std::string::npos) << e;  // SUMO's own message, from its error log
}

TEST(SimulationErrors, UnknownEgo) {
  SimulationConfig c = follow_leader();
  c.ego_id = "nobody";
  EXPECT_NE(error_of(c).find("'nobody'"), std::string::npos);
}

TEST(SimulationErrors, EgoLeavesBeforeTheRequestedFrames) {
  SimulationConfig c;
  c.sumocfg = kScenarios / "crossing_135" / "crossing_135.sumocfg";
  c.ego_id = "crosser";  // drives off the end of its 113 m road after ~13 s
  c.speed_profiles = {{"crosser", {{{0, 5.5556}}}}};
  const std::string e = error_of(c, 400);
  EXPECT_NE(e.find("the ego 'crosser' reached the end of its route at t="), std::string::npos) << e;
}

TEST(SimulationEnd, AnEgoAtTheEndOfItsRouteEndsTheWorldWithItsReason) {
  SimulationConfig c;
  c.sumocfg = kScenarios / "crossing_135" / "crossing_135.sumocfg";
  c.ego_id = "crosser";
  c.speed_profiles = {{"crosser", {{{0, 5.5556}}}}};
  Simulation sim(c);
  int frames = 0;
  while (sim.try_next()) ++frames;
  EXPECT_GT(frames, 0);
  EXPECT_FALSE(sim.try_next()) << "an ended world stays ended";
  ASSERT_FALSE(sim.events().empty());
  const WorldEvent& end = sim.events().back();
  EXPECT_TRUE(end.end);
  EXPECT_EQ(end.frame, frames);
  EXPECT_EQ(end.text, sim.end_reason());
  EXPECT_NE(end.text.find("reached the end of its route"), std::string::npos) << end.text;
  EXPECT_NE(end.text.find("the run ends after " + std::to_string(frames) + " frames"), std::string::npos) << end.text;
  EXPECT_THROW(sim.next(), SimulationError);
}

TEST(SimulationErrors, OneSimulationAtATime) {
  Simulation first(follow_leader());
  EXPECT_NE(error_of(follow_leader()).find("another Simulation"), std::string::npos);
  EXPECT_NO_THROW(first.next());  // the first one is untouched
}

TEST(SimulationErrors, InvalidConfigValues) {
  SimulationConfig c = follow_leader();
  c.dt_s = 0;
  EXPECT_FALSE(error_of(c).empty());
  c = follow_leader();
  c.extra_sumo_options = {"--version"};  // would make SUMO print and stop
  EXPECT_NE(error_of(c).find("--version"), std::string::npos);
  c = follow_leader();
  c.speed_profiles["ego"].knots = {{1, 5}, {0, 5}};
  EXPECT_NE(error_of(c).find("ego"), std::string::npos);
}

}  // namespace
}  // namespace pgt::sim
