#include "tracker/grid/tracker_config.h"

#include <gtest/gtest.h>

#include "tests/tracker/grid/field_count.h"

#include <cmath>
#include <optional>
#include <string>

namespace pgt::grid {
namespace {

TEST(TrackerConfig, DefaultsAreValidAndThePapers) {
  const TrackerConfig c;
  EXPECT_FALSE(validate(c).has_value());
  EXPECT_EQ(c.grid.rows, 400);
  EXPECT_EQ(c.grid.cols, 128);
  EXPECT_DOUBLE_EQ(c.grid.cell_size_m, 0.1);
  EXPECT_EQ(c.particles_per_cell, 50);
  // Q at 20 frames/s: 2.2 cm and 0.22 m/s per frame.
  EXPECT_NEAR(c.position_diffusion_m_per_sqrt_s * std::sqrt(0.05), 0.0224, 1e-4);
  EXPECT_NEAR(c.velocity_diffusion_mps_per_sqrt_s * std::sqrt(0.05), 0.224, 1e-3);
}

TEST(TrackerConfig, ValidationNamesTheField) {
  auto message = [](auto change) {
    TrackerConfig c;
    change(c);
    const auto error = validate(c);
    return error ? error->text() : std::string();
  };
  EXPECT_NE(message([](TrackerConfig& c) { c.particles_per_cell = 0; }).find("tracker.particles_per_cell"), std::string::npos);
  EXPECT_NE(message([](TrackerConfig& c) { c.particles_per_cell = -3; }).find("particles_per_cell"), std::string::npos);
  EXPECT_NE(message([](TrackerConfig& c) { c.grid.cols = 0; }).find("tracker.grid.cols"), std::string::npos);
  EXPECT_NE(message([](TrackerConfig& c) { c.grid.cell_size_m = std::nan(""); }).find("grid.cell_size_m"), std::string::npos);
  EXPECT_NE(message([](TrackerConfig& c) { c.disparity_sigma_px = -1; }).find("disparity_sigma_px"), std::string::npos);
  EXPECT_NE(message([](TrackerConfig& c) { c.init_particles_per_cell = 60; }).find("init_particles_per_cell"), std::string::npos);
  EXPECT_NE(message([](TrackerConfig& c) { c.distance_cue_sigma_scale = 0; }).find("distance_cue_sigma_scale"), std::string::npos);
  EXPECT_NE(message([](TrackerConfig& c) { c.init_vz_min_mps = 5; c.init_vz_max_mps = 1; }).find("init_vz_min_mps"), std::string::npos);
}

std::optional<std::string> set(TrackerConfig& c, const std::string& key, const std::string& value) {
  const auto error = tracker_parameters().set(c, key, value);
  return error ? std::optional<std::string>(error->text()) : std::nullopt;
}

TEST(TrackerConfig, SetParameterByDottedKey) {
  TrackerConfig c;
  EXPECT_FALSE(set(c, "tracker.particles_per_cell", "25").has_value());
  EXPECT_EQ(c.particles_per_cell, 25);
  EXPECT_FALSE(set(c, "tracker.grid.rows", "200").has_value());
  EXPECT_EQ(c.grid.rows, 200);
  EXPECT_FALSE(set(c, "tracker.use_visibility", "false").has_value());
  EXPECT_FALSE(c.use_visibility);
  EXPECT_FALSE(set(c, "tracker.model", "journal").has_value());
  EXPECT_TRUE(c.use_visibility && c.use_distance_cue && c.use_particle_age);
  EXPECT_FALSE(set(c, "tracker.model", "seed").has_value());
  EXPECT_FALSE(c.use_visibility || c.use_distance_cue || c.use_particle_age);

  const auto unknown = set(c, "tracker.particles_per_cel", "25");
  ASSERT_TRUE(unknown.has_value());
  EXPECT_NE(unknown->find("unknown"), std::string::npos);
  EXPECT_TRUE(set(c, "tracker.particles_per_cell", "lots").has_value());
  EXPECT_TRUE(set(c, "tracker.particles_per_cell", "25x").has_value());
  EXPECT_TRUE(set(c, "tracker.particles_per_cell", "0").has_value());  // out of its declared range
  EXPECT_TRUE(set(c, "tracker.use_visibility", "maybe").has_value());
  EXPECT_TRUE(set(c, "tracker.model", "other").has_value());
  EXPECT_EQ(c.particles_per_cell, 25);  // a failed set leaves the value alone
}

TEST(TrackerConfig, SeedIsSixtyFourBitAndNeverWraps) {
  TrackerConfig c;
  EXPECT_FALSE(set(c, "tracker.seed", "1099511627776").has_value());  // 2^40
  EXPECT_EQ(c.seed, 1099511627776ull);
  EXPECT_FALSE(set(c, "tracker.seed", "18446744073709551615").has_value());
  EXPECT_EQ(c.seed, 18446744073709551615ull);
  const auto negative = set(c, "tracker.seed", "-1");
  ASSERT_TRUE(negative.has_value());
  EXPECT_NE(negative->find("tracker.seed: must not be negative"), std::string::npos) << *negative;
  EXPECT_TRUE(set(c, "tracker.seed", "18446744073709551616").has_value());  // 2^64
  EXPECT_EQ(c.seed, 18446744073709551615ull);
}

TEST(TrackerConfig, ListsEveryParameterWithItsValue) {
  TrackerConfig c;
  c.particles_per_cell = 33;
  const auto values = tracker_parameters().values(c);
  bool found = false;
  for (const auto& [key, value] : values) {
    if (key == "tracker.particles_per_cell") found = value == "33";
    TrackerConfig copy;
    EXPECT_FALSE(set(copy, key, value).has_value()) << key << "=" << value;  // round trip
  }
  EXPECT_TRUE(found);
}

// Every field of the struct is declared (the grid's five through their dotted keys, plus the
// tracker.model preset), each with type, unit, default and doc.
TEST(TrackerConfig, EveryFieldIsDeclaredWithUnitAndDoc) {
  const auto infos = tracker_parameters().describe();
  constexpr std::size_t fields = testing::field_count<TrackerConfig>() - 1 + testing::field_count<GridGeometry>();
  EXPECT_EQ(infos.size(), fields + 1) << "a field added to TrackerConfig needs its line in tracker_parameters()";
  for (const auto& info : infos) {
    EXPECT_EQ(info.key.rfind("tracker.", 0), 0u) << info.key;
    EXPECT_FALSE(info.doc.empty()) << info.key;
    EXPECT_FALSE(info.unit.empty()) << info.key;
    EXPECT_FALSE(info.type.empty()) << info.key;
    EXPECT_FALSE(info.default_value.empty()) << info.key;
  }
  EXPECT_FALSE(tracker_parameters().check(TrackerConfig{}).has_value());
}

}  // namespace
}  // namespace pgt::grid
