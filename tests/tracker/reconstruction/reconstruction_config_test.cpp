#include "tracker/reconstruction/reconstruction_config.h"

#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "tests/tracker/grid/field_count.h"

namespace pgt::recon {
namespace {

// One key through the table, then the rules between fields (as make_stage_configs applies them).
std::optional<std::string> apply_setting(ReconstructionConfig& c, const std::string& key, const std::string& value) {
  ReconstructionConfig candidate = c;
  if (auto e = reconstruction_parameters().set(candidate, key, value)) return e->text();
  if (auto e = validate(candidate)) return e->text();
  c = candidate;
  return std::nullopt;
}

TEST(ReconstructionConfig, DefaultsAreValid) { EXPECT_FALSE(validate(ReconstructionConfig{}).has_value()); }

TEST(ReconstructionConfig, AppliesFloatIntAndBoolKeys) {
  ReconstructionConfig c;
  EXPECT_FALSE(apply_setting(c, "reconstruction.static_speed_mps", "0.8"));
  EXPECT_FLOAT_EQ(c.static_speed_mps, 0.8f);
  EXPECT_FALSE(apply_setting(c, "reconstruction.neighbour_reach_cells", "1"));
  EXPECT_EQ(c.neighbour_reach_cells, 1);
  EXPECT_FALSE(apply_setting(c, "reconstruction.use_motion", "false"));
  EXPECT_FALSE(c.use_motion);
  EXPECT_FALSE(apply_setting(c, "reconstruction.join_static_with_moving", "1"));
  EXPECT_TRUE(c.join_static_with_moving);
}

TEST(ReconstructionConfig, RejectsUnknownKeysAndBadValuesNamingTheKey) {
  ReconstructionConfig c;
  const ReconstructionConfig before = c;
  const auto unknown = apply_setting(c, "reconstruction.no_such_field", "1");
  ASSERT_TRUE(unknown.has_value());
  EXPECT_NE(unknown->find("no_such_field"), std::string::npos);
  const auto other_prefix = apply_setting(c, "tracker.static_speed_mps", "1");
  ASSERT_TRUE(other_prefix.has_value());
  const auto not_number = apply_setting(c, "reconstruction.static_speed_mps", "fast");
  ASSERT_TRUE(not_number.has_value());
  EXPECT_NE(not_number->find("static_speed_mps"), std::string::npos);
  EXPECT_TRUE(apply_setting(c, "reconstruction.min_points_per_cell", "2.5").has_value());
  EXPECT_TRUE(apply_setting(c, "reconstruction.use_motion", "maybe").has_value());
  EXPECT_TRUE(apply_setting(c, "reconstruction.static_speed_mps", "0.5x").has_value());
  // Parsable but out of range: validate's message names the field, config unchanged.
  const auto negative = apply_setting(c, "reconstruction.static_speed_mps", "-1");
  ASSERT_TRUE(negative.has_value());
  EXPECT_NE(negative->find("static_speed_mps"), std::string::npos);
  EXPECT_FLOAT_EQ(c.static_speed_mps, before.static_speed_mps);
  EXPECT_TRUE(apply_setting(c, "reconstruction.histogram_bin_deg", "7").has_value());
  EXPECT_FLOAT_EQ(c.histogram_bin_deg, 5.0f);
}

TEST(ReconstructionConfig, ValidateNamesTheField) {
  ReconstructionConfig c;
  c.max_height_m = 0.1f;  // below min_height_m
  const auto error = validate(c);
  ASSERT_TRUE(error.has_value());
  EXPECT_NE(error->text().find("max_height_m"), std::string::npos);
  c = ReconstructionConfig{};
  c.polar_angle_step_deg = 0.01f;
  c.polar_range_cell_fraction = 0.002f;  // 12000 sectors x 2000 rings
  ASSERT_TRUE(validate(c).has_value());
  EXPECT_NE(validate(c)->text().find("polar_range_cell_fraction"), std::string::npos);
  c = ReconstructionConfig{};
  c.polar_max_range_m = 0.5f;
  ASSERT_TRUE(validate(c).has_value());
  EXPECT_NE(validate(c)->text().find("polar_max_range_m"), std::string::npos);
}

TEST(ReconstructionConfig, EveryFieldIsDeclaredWithUnitAndDoc) {
  EXPECT_EQ(reconstruction_parameters().parameters().size(), testing::field_count<ReconstructionConfig>())
      << "a field added to ReconstructionConfig needs its line in reconstruction_parameters()";
  for (const auto& info : reconstruction_parameters().describe()) {
    EXPECT_EQ(info.key.rfind("reconstruction.", 0), 0u) << info.key;
    EXPECT_FALSE(info.doc.empty()) << info.key;
    EXPECT_FALSE(info.unit.empty()) << info.key;
  }
  for (const auto& [key, value] : reconstruction_parameters().values(ReconstructionConfig{})) {
    ReconstructionConfig c;
    EXPECT_FALSE(apply_setting(c, key, value).has_value()) << key << "=" << value;
  }
}

}  // namespace
}  // namespace pgt::recon
