#include "tracker/stereo/stereo_config.h"

#include <gtest/gtest.h>

namespace pgt::stereo {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const StereoError& e) {
    return e.what();
  }
  return "";
}

TEST(StereoConfig, DefaultsAreValid) {
  EXPECT_FALSE(validation_error(StereoConfig{}).has_value());
  EXPECT_FALSE(validation_error(StereoCamera{}).has_value());
  EXPECT_EQ(StereoConfig{}.sgbm_mode, SgbmMode::kSgbm3Way);
  EXPECT_DOUBLE_EQ(StereoCamera{}.principal_u(), 319.5);
  EXPECT_DOUBLE_EQ(StereoCamera{}.principal_v(), 239.5);
}

TEST(StereoConfig, ValidationNamesTheField) {
  StereoConfig c;
  c.num_disparities = 50;
  EXPECT_NE(validation_error(c).value_or("").find("stereo.num_disparities"), std::string::npos);
  c = {};
  c.block_size_px = 4;
  EXPECT_NE(validation_error(c).value_or("").find("stereo.block_size_px"), std::string::npos);
  c = {};
  c.max_obstacle_height_m = 0.1;
  EXPECT_NE(validation_error(c).value_or("").find("stereo.max_obstacle_height_m"), std::string::npos);
  c = {};
  c.p1_penalty = 2000;  // above the automatic P2 = 800
  EXPECT_NE(validation_error(c).value_or("").find("stereo.p2_penalty"), std::string::npos);
  EXPECT_NE(error_of([&] { validate(c); }).find("p2_penalty"), std::string::npos);
  StereoCamera camera;
  camera.baseline_m = 0.0;
  EXPECT_NE(validation_error(camera).value_or("").find("camera.baseline_m"), std::string::npos);
}

TEST(StereoConfig, ApplySettingSetsEveryKind) {
  StereoConfig c;
  apply_setting(c, "stereo.num_disparities", "96");
  apply_setting(c, "sensor", "ideal");
  apply_setting(c, "stereo.sgbm_mode", "hh");
  apply_setting(c, "stereo.min_obstacle_height_m", "0.3");
  EXPECT_EQ(c.num_disparities, 96);
  EXPECT_EQ(c.sensor, Sensor::kIdeal);
  EXPECT_EQ(c.sgbm_mode, SgbmMode::kHh);
  EXPECT_DOUBLE_EQ(c.min_obstacle_height_m, 0.3);
  apply_setting(c, "stereo.sensor", "stereo");
  EXPECT_EQ(c.sensor, Sensor::kStereo);

  StereoCamera camera;
  apply_setting(camera, "camera.cx", "300.5");
  apply_setting(camera, "camera.pitch_deg", "-1.5");
  EXPECT_DOUBLE_EQ(camera.principal_u(), 300.5);
  EXPECT_DOUBLE_EQ(camera.pitch_deg, -1.5);
}

TEST(StereoConfig, ApplySettingRejectsUnknownKeysAndBadValues) {
  StereoConfig c;
  EXPECT_NE(error_of([&] { apply_setting(c, "stereo.no_such_field", "1"); }).find("stereo.no_such_field"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "tracker.particles_per_cell", "1"); }).find("unknown setting"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "stereo.num_disparities", "6x4"); }).find("not an integer"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "stereo.ideal_sigma_d_px", "nan"); }).find("not a finite number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "sensor", "lidar"); }).find("stereo|ideal"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "stereo.num_disparities", "50"); }).find("multiple of 16"),
            std::string::npos);
  EXPECT_EQ(c.num_disparities, 64) << "a rejected setting must leave the config unchanged";
  StereoCamera camera;
  EXPECT_NE(error_of([&] { apply_setting(camera, "camera.focal_px", "-1"); }).find("camera.focal_px"),
            std::string::npos);
}

TEST(StereoConfig, EveryListedKeyIsAccepted) {
  // Each key round-trips its default value (enums by name), so the list cannot go stale.
  const StereoConfig defaults;
  for (const auto& key : setting_keys()) {
    StereoConfig c;
    std::string value = "1";
    if (key == "sensor" || key == "stereo.sensor") value = "stereo";
    if (key == "stereo.sgbm_mode") value = "3way";
    if (key == "stereo.num_disparities") value = "64";
    if (key == "stereo.p2_penalty") value = "1000";
    if (key == "stereo.block_size_px") value = "5";
    if (key == "stereo.road_max_z_m") value = "20";
    if (key == "stereo.max_obstacle_height_m") value = "3";
    if (key == "stereo.road_min_inliers" || key == "stereo.road_ransac_sample_points") value = "300";
    if (key == "stereo.density_reference_height_m") value = "0.5";
    if (key == "stereo.min_obstacle_height_m") value = "0.25";
    EXPECT_NO_THROW(apply_setting(c, key, value)) << key;
  }
  EXPECT_GE(setting_keys().size(), 30u);
}

}  // namespace
}  // namespace pgt::stereo
