#include "tracker/grid/tracker_config.h"

#include <gtest/gtest.h>

#include <cmath>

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
    return error ? *error : std::string();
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

TEST(TrackerConfig, SetParameterByDottedKey) {
  TrackerConfig c;
  EXPECT_FALSE(set_parameter(c, "particles_per_cell", "25").has_value());
  EXPECT_EQ(c.particles_per_cell, 25);
  EXPECT_FALSE(set_parameter(c, "grid.rows", "200").has_value());
  EXPECT_EQ(c.grid.rows, 200);
  EXPECT_FALSE(set_parameter(c, "use_visibility", "false").has_value());
  EXPECT_FALSE(c.use_visibility);
  EXPECT_FALSE(set_parameter(c, "model", "journal").has_value());
  EXPECT_TRUE(c.use_visibility && c.use_distance_cue && c.use_particle_age);
  EXPECT_FALSE(set_parameter(c, "model", "seed").has_value());
  EXPECT_FALSE(c.use_visibility || c.use_distance_cue || c.use_particle_age);

  const auto unknown = set_parameter(c, "particles_per_cel", "25");
  ASSERT_TRUE(unknown.has_value());
  EXPECT_NE(unknown->find("unknown"), std::string::npos);
  EXPECT_TRUE(set_parameter(c, "particles_per_cell", "lots").has_value());
  EXPECT_TRUE(set_parameter(c, "particles_per_cell", "25x").has_value());
  EXPECT_TRUE(set_parameter(c, "use_visibility", "maybe").has_value());
  EXPECT_TRUE(set_parameter(c, "model", "other").has_value());
  EXPECT_EQ(c.particles_per_cell, 25);  // a failed set leaves the value alone
}

TEST(TrackerConfig, ListsEveryParameterWithItsValue) {
  TrackerConfig c;
  c.particles_per_cell = 33;
  const auto params = list_parameters(c);
  bool found = false;
  for (const auto& [key, value] : params) {
    if (key == "particles_per_cell") found = value == "33";
    TrackerConfig copy;
    EXPECT_FALSE(set_parameter(copy, key, value).has_value()) << key << "=" << value;  // round trip
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace pgt::grid
