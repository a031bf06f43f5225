#include "tracker/objects/object_config.h"

#include <gtest/gtest.h>

namespace pgt::objects {
namespace {

TEST(ObjectConfig, DefaultsAreValidAndEveryKeyIsDeclared) {
  EXPECT_FALSE(validate(ObjectConfig{}));
  for (const auto& info : object_parameters().describe()) EXPECT_EQ(info.key.rfind("objects.", 0), 0u) << info.key;
}

TEST(ObjectConfig, SetsByKeyAndRefusesBadValuesNamingTheKey) {
  ObjectConfig c;
  EXPECT_FALSE(object_parameters().set(c, "objects.motion", "ca"));
  EXPECT_EQ(c.motion, MotionModel::kConstantAcceleration);
  const auto bad = object_parameters().set(c, "objects.gate_chi2", "-1");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->key, "objects.gate_chi2");
  c = ObjectConfig{};
  c.confirm_hits = 6;
  const auto rule = validate(c);
  ASSERT_TRUE(rule);
  EXPECT_EQ(rule->key, "objects.confirm_hits");
  c = ObjectConfig{};
  c.face_steady_sigma_px = c.face_disparity_sigma_px + 0.1;  // a still face noisier than a moving one
  const auto steady = validate(c);
  ASSERT_TRUE(steady);
  EXPECT_EQ(steady->key, "objects.face_steady_sigma_px");
}

}  // namespace
}  // namespace pgt::objects
