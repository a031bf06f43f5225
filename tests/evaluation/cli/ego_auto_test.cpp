// `pgt run --sumocfg` without --ego: the automatic ego on a small configuration of our own (the
// follow_leader net, a straight 600 m road east, with routes written here), frames up to the
// configuration's end, and the no-actor warning of an ego that sees nobody.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "evaluation/cli/commands.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

// A configuration on the follow_leader net (a straight 600 m road east) with the given vehicles
// (routes XML lines on route "r", vTypes "car" at 8 m/s and "fast" at 16 m/s) and end time.
fs::path write_road_configuration(const fs::path& dir, const std::string& name, const std::string& vehicles,
                                  const std::string& end_s) {
  fs::create_directories(dir);
  fs::copy_file(fs::path(PGT_SOURCE_DIR) / "scenarios" / "follow_leader" / "follow_leader.net.xml", dir / "road.net.xml");
  std::ofstream(dir / (name + ".rou.xml")) <<
      "<routes>\n"
      "  <vType id=\"car\" length=\"4.5\" width=\"1.8\" height=\"1.5\" maxSpeed=\"8\" sigma=\"0\" speedDev=\"0\"/>\n"
      "  <vType id=\"fast\" length=\"4.5\" width=\"1.8\" height=\"1.5\" maxSpeed=\"16\" sigma=\"0\" speedDev=\"0\"/>\n"
      "  <route id=\"r\" edges=\"road\"/>\n" << vehicles << "</routes>\n";
  const fs::path cfg = dir / (name + ".sumocfg");
  std::ofstream(cfg) << "<configuration>\n"
                        "  <input><net-file value=\"road.net.xml\"/><route-files value=\"" << name << ".rou.xml\"/></input>\n"
                        "  <time><begin value=\"0\"/><end value=\"" << end_s << "\"/></time>\n"
                        "</configuration>\n";
  return cfg;
}

// "watcher" drives 22 m behind "ahead" at the same speed (ahead in its view all the way);
// "runner" starts 280 m further on and drives away at twice the speed, seeing nobody.
fs::path write_configuration(const fs::path& dir) {
  return write_road_configuration(
      dir, "three",
      "  <vehicle id=\"runner\" type=\"fast\" route=\"r\" depart=\"0\" departPos=\"350\" departSpeed=\"16\"/>\n"
      "  <vehicle id=\"watcher\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"20\" departSpeed=\"8\"/>\n"
      "  <vehicle id=\"ahead\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"46.5\" departSpeed=\"8\"/>\n",
      "2");
}

nlohmann::json metrics(const fs::path& out) { return nlohmann::json::parse(testing::read_text(out / "metrics.json")); }

TEST(EgoAuto, ChoosesTheVehicleThatSeesOthersAndRunsToTheConfigurationsEnd) {
  const fs::path cfg = write_configuration(testing::scratch_dir("ego_auto", "config"));
  const fs::path out = testing::scratch_dir("ego_auto", "auto");
  ::testing::internal::CaptureStderr();
  const int rc = pgt_main({"run", "--sumocfg", cfg.string(), "--set", "sensor=ideal", "--no-report", "--no-cache",
                           "--out", out.string()});
  const std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_NE(rc, 2) << err;
  EXPECT_NE(err.find("pgt run: ego auto: watcher ("), std::string::npos) << err;
  EXPECT_NE(err.find("actor-frames in view over 2 s; next best"), std::string::npos) << err;
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
  const auto m = metrics(out);
  EXPECT_EQ(m.at("frames").get<int>(), 40) << "2 s of end time at 0.05 s";
  ASSERT_TRUE(m.at("objects").contains("ahead")) << m.dump(2);
  EXPECT_GT(m.at("objects").at("ahead").at("frames_visible").get<int>(), 0);
  ASSERT_TRUE(m.at("warnings").is_array());
  EXPECT_TRUE(m.at("warnings").empty());
}

TEST(EgoAuto, AnEgoThatSeesNobodyIsWarnedAbout) {
  const fs::path cfg = write_configuration(testing::scratch_dir("ego_auto", "config_forced"));
  const fs::path out = testing::scratch_dir("ego_auto", "forced");
  ::testing::internal::CaptureStderr();
  const int rc = pgt_main({"run", "--sumocfg", cfg.string(), "--ego", "runner", "--frames", "20", "--set", "sensor=ideal",
                           "--no-report", "--no-cache", "--out", out.string()});
  const std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_NE(rc, 2) << err;
  EXPECT_EQ(err.find("pgt run: ego auto:"), std::string::npos) << "--ego and --frames given: no pre-pass";
  const std::string warning = "the ego 'runner' saw no actor in 20 frames; try --ego auto or another --ego ID";
  EXPECT_NE(err.find("pgt run: warning: " + warning), std::string::npos) << err;
  const auto m = metrics(out);
  EXPECT_EQ(m.at("frames").get<int>(), 20);
  ASSERT_EQ(m.at("warnings").size(), 1u) << m.dump(2);
  EXPECT_EQ(m.at("warnings").at(0).get<std::string>(), warning);
}

// Traffic that builds up: "alone" departs first onto the empty road; "follower" and "leader"
// depart 3 s later, leader 22 m ahead. A run of 20 frames (1 s) of alone would see nobody.
fs::path write_late_pair(const fs::path& dir) {
  return write_road_configuration(
      dir, "late",
      "  <vehicle id=\"alone\" type=\"car\" route=\"r\" depart=\"0\" departPos=\"300\" departSpeed=\"8\"/>\n"
      "  <vehicle id=\"follower\" type=\"car\" route=\"r\" depart=\"3\" departPos=\"20\" departSpeed=\"8\"/>\n"
      "  <vehicle id=\"leader\" type=\"car\" route=\"r\" depart=\"3\" departPos=\"46.5\" departSpeed=\"8\"/>\n",
      "30");
}

TEST(EgoAuto, WithFramesGivenAVehicleDepartingLaterIsRankedOverItsOwnFrames) {
  const fs::path cfg = write_late_pair(testing::scratch_dir("ego_auto", "config_late"));
  const fs::path out = testing::scratch_dir("ego_auto", "late");
  ::testing::internal::CaptureStderr();
  int rc = pgt_main({"run", "--sumocfg", cfg.string(), "--frames", "20", "--set", "sensor=ideal", "--no-report",
                     "--no-cache", "--out", out.string()});
  std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_NE(rc, 2) << err;
  EXPECT_NE(err.find("pgt run: ego auto: follower (20 moving actor-frames in view in its first 20 frames from t=3.05 s; "
                     "next best alone with 0; of the vehicles departing within 300 s)"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("warning"), std::string::npos) << err;
  auto m = metrics(out);
  EXPECT_EQ(m.at("frames").get<int>(), 20);
  ASSERT_TRUE(m.at("objects").contains("leader")) << m.dump(2);
  EXPECT_EQ(m.at("objects").at("leader").at("frames_visible").get<int>(), 20);

  // Searching only the first second leaves alone, the only vehicle there, which sees nobody.
  const fs::path early = testing::scratch_dir("ego_auto", "late_no_search");
  ::testing::internal::CaptureStderr();
  rc = pgt_main({"run", "--sumocfg", cfg.string(), "--frames", "20", "--set", "sensor=ideal", "--set",
                 "sumo.ego_search_s=1", "--no-report", "--no-cache", "--out", early.string()});
  err = ::testing::internal::GetCapturedStderr();
  ASSERT_NE(rc, 2) << err;
  EXPECT_NE(err.find("pgt run: ego auto: alone (0 moving actor-frames"), std::string::npos) << err;
  EXPECT_NE(err.find("the ego 'alone' saw no actor in 20 frames"), std::string::npos) << err;
}

}  // namespace
}  // namespace pgt::eval
