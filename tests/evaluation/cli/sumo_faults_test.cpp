// What SUMO may do to a run that a scenario's author did not plan, on small configurations of our
// own (the follow_leader net: one lane, 600 m east): an ego that reaches the end of its route,
// collides, is teleported, or departs late; actors that appear and vanish in the camera's view.
// The run ends or goes on as documented (sim/simulation.h, Simulation::try_next), says what
// happened (stderr and metrics.json `warnings`) and its metrics cover the frames that ran.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <algorithm>
#include <string>

#include <nlohmann/json.hpp>

#include "evaluation/cli/commands.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

const char* kCar = "  <vType id=\"car\" length=\"4.5\" width=\"1.8\" height=\"1.5\" maxSpeed=\"15\" sigma=\"0\" speedDev=\"0\"/>\n";

// A configuration in `dir` of the follow_leader net with these vehicles; `processing` goes into the
// .sumocfg's <processing> block (e.g. a collision action).
fs::path write_configuration(const fs::path& dir, const std::string& vehicles, double end_s,
                             const std::string& processing = "") {
  fs::create_directories(dir);
  fs::copy_file(fs::path(PGT_SOURCE_DIR) / "scenarios" / "follow_leader" / "follow_leader.net.xml", dir / "road.net.xml");
  std::ofstream(dir / "cars.rou.xml") << "<routes>\n" << kCar
                                      << "  <route id=\"r\" edges=\"road\"/>\n" << vehicles << "</routes>\n";
  const fs::path cfg = dir / "faults.sumocfg";
  std::ofstream(cfg) << "<configuration>\n"
                        "  <input><net-file value=\"road.net.xml\"/><route-files value=\"cars.rou.xml\"/></input>\n"
                        "  <time><begin value=\"0\"/><end value=\""
                     << end_s << "\"/></time>\n"
                     << (processing.empty() ? "" : "  <processing>" + processing + "</processing>\n")
                     << "</configuration>\n";
  return cfg;
}

struct RunResult {
  int rc = 0;
  std::string err;
  nlohmann::json metrics;
};

RunResult run_pgt(const fs::path& cfg, const fs::path& out, const std::vector<std::string>& extra) {
  // The ideal sensor on a half-size camera: these tests are about the world, not the images.
  std::vector<std::string> args = {"run", "--sumocfg", cfg.string(), "--ego", "ego", "--set", "sensor=ideal",
                                   "--set", "camera.width=320", "--set", "camera.height=240", "--set", "camera.focal_px=300",
                                   "--no-report", "--out", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  ::testing::internal::CaptureStderr();
  RunResult r;
  r.rc = pgt_main(args);
  r.err = ::testing::internal::GetCapturedStderr();
  if (fs::exists(out / "metrics.json")) r.metrics = nlohmann::json::parse(testing::read_text(out / "metrics.json"));
  return r;
}

bool has_warning(const nlohmann::json& m, const std::string& part) {
  for (const auto& w : m.at("warnings"))
    if (w.get<std::string>().find(part) != std::string::npos) return true;
  return false;
}

// The ego starts 70 m before the end of the road at 15 m/s, "ahead" 30 m in front of it (inserted
// first, so that SUMO's insertion check finds the gap safe): the ego reaches the end of its route
// after 70 m, at t = 4.7 s (93 frames of 0.05 s), "ahead" 2 s earlier, in view.
const std::string kNearTheEnd =
    "  <vehicle id=\"ahead\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"560\" departSpeed=\"15\"/>\n"
    "  <vehicle id=\"ego\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"530\" departSpeed=\"15\"/>\n";

TEST(SumoFaults, AnEgoThatReachesTheEndOfItsRouteEndsTheRunAndTheMetricsCoverTheFramesRun) {
  const fs::path cfg = write_configuration(testing::scratch_dir("sumo_faults", "end_config"), kNearTheEnd, 60);
  const fs::path cache = testing::scratch_dir("sumo_faults", "end_cache");
  const fs::path out = testing::scratch_dir("sumo_faults", "end");
  const RunResult r = run_pgt(cfg, out, {"--frames", "200", "--cache", cache.string()});
  ASSERT_NE(r.rc, 2) << r.err;
  const int frames = r.metrics.at("frames").get<int>();
  EXPECT_GE(frames, 88);
  EXPECT_LE(frames, 98) << "70 m at 15 m/s: 4.7 s";
  const std::string said = "the ego 'ego' reached the end of its route at t=";
  EXPECT_NE(r.err.find("pgt run: warning: " + said), std::string::npos) << r.err;
  EXPECT_TRUE(has_warning(r.metrics, said + "")) << r.metrics.dump(2);
  EXPECT_TRUE(has_warning(r.metrics, "the run ends after " + std::to_string(frames) + " frames of the 200 asked"))
      << r.metrics.dump(2);
  ASSERT_TRUE(r.metrics.at("objects").contains("ahead"));
  EXPECT_GT(r.metrics.at("objects").at("ahead").at("frames_visible").get<int>(), 0);
  EXPECT_LE(r.metrics.at("objects").at("ahead").at("frames_visible").get<int>(), frames);

  // Replayed from the sensor cache, the run ends at the same frame with the same words, whatever
  // the frames asked (the recording is the whole world).
  const fs::path again = testing::scratch_dir("sumo_faults", "end_replayed");
  const RunResult replay = run_pgt(cfg, again, {"--frames", "300", "--cache", cache.string()});
  ASSERT_NE(replay.rc, 2) << replay.err;
  EXPECT_NE(replay.err.find("sensor cache: replaying"), std::string::npos) << replay.err;
  EXPECT_EQ(replay.metrics.at("frames").get<int>(), frames);
  EXPECT_EQ(replay.metrics.at("objects"), r.metrics.at("objects"));
  EXPECT_TRUE(has_warning(replay.metrics, "the run ends after " + std::to_string(frames) + " frames of the 300 asked"))
      << replay.metrics.dump(2);
}

// The ego drives at 15 m/s with a braking of 0.5 m/s² (emergency too); "wall" is put 30 m in front
// of it at t = 1 s (SUMO's insertion checks off) and stands there, so the ego cannot stop and runs
// into it about 2 s later.
std::string crash_vehicles() {
  return "  <vType id=\"weak_brakes\" length=\"4.5\" width=\"1.8\" height=\"1.5\" maxSpeed=\"15\" sigma=\"0\" speedDev=\"0\""
         " decel=\"0.5\" emergencyDecel=\"0.5\" apparentDecel=\"0.5\"/>\n"
         "  <vehicle id=\"ego\" type=\"weak_brakes\" route=\"r\" depart=\"0\" departPos=\"20\" departSpeed=\"15\"/>\n"
         "  <vehicle id=\"wall\" type=\"car\" route=\"r\" depart=\"1\" departPos=\"80\" departSpeed=\"0\" insertionChecks=\"none\">"
         "<stop lane=\"road_0\" endPos=\"85\" duration=\"1000\"/></vehicle>\n";
}

TEST(SumoFaults, ACollisionIsReportedAndTheRunGoesOnWhenSumoOnlyWarns) {
  const fs::path cfg = write_configuration(testing::scratch_dir("sumo_faults", "warn_config"), crash_vehicles(), 60,
                                           "<collision.action value=\"warn\"/>");
  const fs::path out = testing::scratch_dir("sumo_faults", "warn");
  const RunResult r = run_pgt(cfg, out, {"--frames", "140", "--no-cache"});
  ASSERT_NE(r.rc, 2) << r.err;
  EXPECT_EQ(r.metrics.at("frames").get<int>(), 140) << "SUMO only warns: the run goes on";
  EXPECT_NE(r.err.find("pgt run: warning: the ego 'ego' collided with 'wall' at t="), std::string::npos) << r.err;
  EXPECT_TRUE(has_warning(r.metrics, "collided with 'wall'")) << r.metrics.dump(2);
  EXPECT_FALSE(has_warning(r.metrics, "the run ends")) << r.metrics.dump(2);
}

TEST(SumoFaults, AnEgoThatSumoTeleportsAfterACollisionEndsTheRun) {
  const fs::path cfg = write_configuration(testing::scratch_dir("sumo_faults", "teleport_config"), crash_vehicles(), 60,
                                           "<collision.action value=\"teleport\"/>");
  const fs::path out = testing::scratch_dir("sumo_faults", "teleport");
  const RunResult r = run_pgt(cfg, out, {"--frames", "200", "--no-cache"});
  ASSERT_NE(r.rc, 2) << r.err;
  const int frames = r.metrics.at("frames").get<int>();
  EXPECT_LT(frames, 200);
  EXPECT_GT(frames, 30) << "the crash comes after about 3 s";
  EXPECT_TRUE(has_warning(r.metrics, "collided with 'wall'")) << r.metrics.dump(2);
  EXPECT_TRUE(has_warning(r.metrics, "the ego 'ego' was teleported by SUMO")) << r.metrics.dump(2);
  EXPECT_TRUE(has_warning(r.metrics, "the run ends after " + std::to_string(frames) + " frames")) << r.metrics.dump(2);
}

TEST(SumoFaults, ActorsThatAppearAndVanishInViewAreCoveredWhileTheyAreThere) {
  // One lane, everyone at 10 m/s: "leaver" drives 25 m ahead and leaves the road at 80 m (its arrivalPos), in view, at
  // t = 3.5 s; then "arriver" is inserted 40 m ahead of the ego at t = 4 s.
  const std::string vehicles =
      "  <vType id=\"ten\" length=\"4.5\" width=\"1.8\" height=\"1.5\" maxSpeed=\"10\" sigma=\"0\" speedDev=\"0\"/>\n"
      "  <vehicle id=\"ego\" type=\"ten\" route=\"r\" depart=\"0\" departPos=\"20\" departSpeed=\"10\"/>\n"
      "  <vehicle id=\"leaver\" type=\"ten\" route=\"r\" depart=\"0\" departPos=\"45\" departSpeed=\"10\" arrivalPos=\"80\"/>\n"
      "  <vehicle id=\"arriver\" type=\"ten\" route=\"r\" depart=\"4\" departPos=\"100\" departSpeed=\"10\"/>\n";
  const fs::path cfg = write_configuration(testing::scratch_dir("sumo_faults", "vanish_config"), vehicles, 60);
  const fs::path out = testing::scratch_dir("sumo_faults", "vanish");
  const RunResult r = run_pgt(cfg, out, {"--frames", "160", "--no-cache"});
  ASSERT_NE(r.rc, 2) << r.err;
  EXPECT_EQ(r.metrics.at("frames").get<int>(), 160);
  const auto& objects = r.metrics.at("objects");
  ASSERT_TRUE(objects.contains("leaver")) << objects.dump(2);
  ASSERT_TRUE(objects.contains("arriver")) << objects.dump(2);
  // leaver: 35 m at 10 m/s, 3.5 s = 70 frames at most; arriver: from frame 80 on.
  const int leaver = objects.at("leaver").at("frames_visible").get<int>();
  const int arriver = objects.at("arriver").at("frames_visible").get<int>();
  EXPECT_GT(leaver, 40);
  EXPECT_LE(leaver, 71);
  EXPECT_GT(arriver, 65);
  EXPECT_LE(arriver, 81);
  // Both have finite speed errors over the frames they were there.
  EXPECT_TRUE(objects.at("leaver").at("speed_mae_all_kmh").is_number());
  EXPECT_TRUE(objects.at("arriver").at("speed_mae_all_kmh").is_number());
}

// "blocker" stands on the ego's departure position for 3 s, so SUMO inserts the ego late; SUMO
// runs with --no-warnings, so the bench says so itself.
const std::string kBlocked =
    "  <vehicle id=\"blocker\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"20\" departSpeed=\"0\">"
    "<stop lane=\"road_0\" endPos=\"25\" duration=\"3\"/></vehicle>\n"
    "  <vehicle id=\"ego\" type=\"car\" route=\"r\" depart=\"0.5\" departPos=\"20\" departSpeed=\"0\"/>\n";

TEST(SumoFaults, AnEgoThatDepartsLateIsWarnedAbout) {
  const fs::path cfg = write_configuration(testing::scratch_dir("sumo_faults", "late_config"), kBlocked, 60);
  const fs::path out = testing::scratch_dir("sumo_faults", "late");
  const RunResult r = run_pgt(cfg, out, {"--frames", "20", "--no-cache"});
  ASSERT_NE(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("pgt run: warning: the ego 'ego' departed at t="), std::string::npos) << r.err;
  EXPECT_TRUE(has_warning(r.metrics, "after it was due (t=0.5 s): SUMO could not insert it earlier")) << r.metrics.dump(2);
}

TEST(SumoFaults, AnEgoThatSumoNeverInsertsNamesTheCause) {
  // The blocker stays for the configuration's whole time: the ego is due but never inserted.
  std::string vehicles = kBlocked;
  vehicles.replace(vehicles.find("duration=\"3\""), 12, "duration=\"100\"");
  const fs::path cfg = write_configuration(testing::scratch_dir("sumo_faults", "never_config"), vehicles, 20);
  const fs::path out = testing::scratch_dir("sumo_faults", "never");
  const RunResult r = run_pgt(cfg, out, {"--frames", "20", "--no-cache"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("ego vehicle 'ego' was due at t=0.5 s but SUMO could not insert it (its departure lane or "
                       "position stays occupied"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "nothing written for a run that never started";
}

}  // namespace
}  // namespace pgt::eval
