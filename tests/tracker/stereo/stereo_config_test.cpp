#include "tracker/stereo/stereo_config.h"

#include <gtest/gtest.h>

#include <functional>

#include "tests/tracker/grid/field_count.h"

namespace pgt::stereo {
namespace {

std::string error_of(const std::optional<params::ParameterError>& error) { return error ? error->text() : ""; }

void apply_setting(StereoConfig& c, const std::string& key, const std::string& value) {
  if (auto e = stereo_parameters().set(c, key, value)) throw StereoError(e->text());
}
void apply_setting(StereoCamera& c, const std::string& key, const std::string& value) {
  if (auto e = camera_parameters().set(c, key, value)) throw StereoError(e->text());
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const StereoError& e) {
    return e.what();
  }
  return "";
}

TEST(StereoConfig, DefaultsAreValid) {
  EXPECT_FALSE(validate(StereoConfig{}).has_value());
  EXPECT_FALSE(validate(StereoCamera{}).has_value());
  EXPECT_EQ(StereoConfig{}.sgbm_mode, SgbmMode::kSgbm3Way);
  EXPECT_DOUBLE_EQ(StereoCamera{}.principal_u(), 319.5);
  EXPECT_DOUBLE_EQ(StereoCamera{}.principal_v(), 239.5);
}

TEST(StereoConfig, ValidationNamesTheField) {
  StereoConfig c;
  c.num_disparities = 50;
  EXPECT_NE(error_of(validate(c)).find("stereo.num_disparities"), std::string::npos);
  c = {};
  c.block_size_px = 4;
  EXPECT_NE(error_of(validate(c)).find("stereo.block_size_px"), std::string::npos);
  c = {};
  c.max_obstacle_height_m = 0.1;
  EXPECT_NE(error_of(validate(c)).find("stereo.max_obstacle_height_m"), std::string::npos);
  c = {};
  c.p1_penalty = 2000;  // above the automatic P2 = 800
  EXPECT_NE(error_of(validate(c)).find("stereo.p2_penalty"), std::string::npos);
  EXPECT_NE(error_of([&] { require_valid(StereoCamera{}, c); }).find("p2_penalty"), std::string::npos);
  StereoCamera camera;
  camera.baseline_m = 0.0;
  EXPECT_NE(error_of(validate(camera)).find("camera.baseline_m"), std::string::npos);
  camera = {};
  camera.cx = 700.0;
  EXPECT_EQ(error_of(validate(camera)), "camera.cx: must lie inside the image");
}

TEST(StereoConfig, ApplySettingSetsEveryKind) {
  StereoConfig c;
  apply_setting(c, "stereo.num_disparities", "96");
  apply_setting(c, "stereo.sensor", "ideal");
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
  apply_setting(camera, "camera.cx", "auto");
  EXPECT_DOUBLE_EQ(camera.principal_u(), 319.5);
}

TEST(StereoConfig, ApplySettingRejectsUnknownKeysAndBadValues) {
  StereoConfig c;
  EXPECT_NE(error_of([&] { apply_setting(c, "stereo.no_such_field", "1"); }).find("stereo.no_such_field: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "tracker.particles_per_cell", "1"); }).find("unknown key"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "stereo.num_disparities", "6x4"); }).find("expected an integer"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "stereo.ideal_sigma_d_px", "nan"); }).find("finite number"),
            std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "stereo.sensor", "lidar"); }).find("expected stereo or ideal"), std::string::npos);
  EXPECT_NE(error_of([&] { apply_setting(c, "stereo.num_disparities", "-16"); }).find("must be > 0"), std::string::npos);
  EXPECT_EQ(c.num_disparities, 64) << "a rejected setting must leave the config unchanged";
  StereoCamera camera;
  EXPECT_NE(error_of([&] { apply_setting(camera, "camera.focal_px", "-1"); }).find("camera.focal_px"),
            std::string::npos);
}

TEST(StereoConfig, EveryFieldIsDeclaredWithUnitAndDoc) {
  // Each key round-trips its default value (enums by name), so the list cannot go stale.
  for (const auto& [key, value] : stereo_parameters().values(StereoConfig{})) {
    StereoConfig c;
    EXPECT_NO_THROW(apply_setting(c, key, value)) << key << "=" << value;
  }
  for (const auto& [key, value] : camera_parameters().values(StereoCamera{})) {
    StereoCamera c;
    EXPECT_NO_THROW(apply_setting(c, key, value)) << key << "=" << value;
  }
  EXPECT_EQ(stereo_parameters().parameters().size(), testing::field_count<StereoConfig>())
      << "a field added to StereoConfig needs its line in stereo_parameters()";
  EXPECT_EQ(camera_parameters().parameters().size(), 9u) << "StereoCamera's fields (it holds optionals: counted by hand)";
  for (const auto& info : stereo_parameters().describe()) {
    EXPECT_FALSE(info.doc.empty()) << info.key;
    EXPECT_FALSE(info.unit.empty()) << info.key;
  }
  for (const auto& info : camera_parameters().describe()) {
    EXPECT_FALSE(info.doc.empty()) << info.key;
    EXPECT_FALSE(info.unit.empty()) << info.key;
  }
}

}  // namespace
}  // namespace pgt::stereo
