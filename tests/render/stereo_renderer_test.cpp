#include "render/stereo_renderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <cstring>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "tests/render/test_scenes.h"

namespace pgt::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::size_t at(const StereoFrame& f, int row, int col) {
  return static_cast<std::size_t>(row) * static_cast<std::size_t>(f.width) + static_cast<std::size_t>(col);
}

// Depth of the flat road (z = 0) at image row v for a camera height h, focal f, pitch p:
// the pixel ray (0, (v - cy)/f, 1) in camera axes drops sin p + (v - cy)/f cos p per unit Z.
double analytic_road_depth(const CameraRig& rig, double v) {
  const double p = rig.pitch_deg * kPi / 180.0;
  const double drop = std::sin(p) + (v - rig.principal_v()) / rig.focal_px * std::cos(p);
  return drop > 0 ? rig.height_m / drop : std::numeric_limits<double>::infinity();
}

struct RoadCase {
  double pitch_deg;
  double cy;  // < 0: image centre
};

class FlatRoadDepth : public ::testing::TestWithParam<RoadCase> {};

TEST_P(FlatRoadDepth, MatchesAnalyticDepthPerRowAndSkyAboveHorizon) {
  CameraRig rig;
  rig.pitch_deg = GetParam().pitch_deg;
  rig.cy = GetParam().cy;
  // A 12 m wide lane: the central columns see only asphalt (no markings) out to 150 m.
  StereoRenderer renderer(rig, test::straight_lane(12.0));
  const StereoFrame frame = renderer.render(RigPose{}, {});
  ASSERT_EQ(frame.width, rig.width);
  ASSERT_EQ(frame.depth.size(), static_cast<std::size_t>(rig.width * rig.height));

  int rows_checked = 0;
  double worst = 0;
  for (int v = 0; v < rig.height; ++v) {
    const double expected = analytic_road_depth(rig, v);
    for (int u = 310; u < 330; ++u) {
      const float depth = frame.depth[at(frame, v, u)];
      if (expected <= 150.0) {
        const double rel = std::abs(depth - expected) / expected;
        worst = std::max(worst, rel);
        ASSERT_LT(rel, 1e-3) << "row " << v << " col " << u << ": " << depth << " m, expected " << expected;
        EXPECT_EQ(frame.ids[at(frame, v, u)], 0u);
      } else if (expected > 1.2 * rig.far_m) {  // sky above the horizon or beyond far_m
        ASSERT_TRUE(std::isinf(depth)) << "row " << v << " col " << u << ": " << depth;
      }
    }
    if (expected <= 150.0) ++rows_checked;
  }
  EXPECT_GT(rows_checked, 100);
  RecordProperty("worst_relative_error", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(PitchAndPrincipalPoint, FlatRoadDepth,
                         ::testing::Values(RoadCase{0.0, -1}, RoadCase{4.0, -1}, RoadCase{-2.0, -1},
                                           RoadCase{1.5, 200.25}));

// A box whose front face is fronto-parallel at Z = 10 m, sized so that its edges project to
// quarter-pixel positions: columns 300..340 and rows 201..317 exactly (pixel centres at
// integers, principal point (319.5, 239.5)). A half-pixel convention error would move an edge.
struct KnownBox {
  static constexpr double kDepth = 10.0;
  static constexpr double kU0 = 299.7, kU1 = 340.3, kVTop = 200.3;
  static ActorBox make(const CameraRig& rig) {
    const double cx = rig.principal_u(), cy = rig.principal_v(), f = rig.focal_px;
    const double x0 = (kU0 - cx) * kDepth / f, x1 = (kU1 - cx) * kDepth / f;  // ego x (right)
    const double top = rig.height_m - (kVTop - cy) * kDepth / f;              // above the road
    ActorBox box;
    box.id = 42;
    box.shape = ActorShape::kBox;
    box.length_m = 2.0;
    box.x = kDepth + 0.5 * box.length_m;  // heading 0: forward is world +x
    box.y = -0.5 * (x0 + x1);             // world y is left: ego x = -y
    box.width_m = x1 - x0;
    box.height_m = top;
    return box;
  }
};

TEST(StereoRenderer, BoxAtKnownDistanceHasExactDepthIdsAndPixelEdges) {
  const CameraRig rig;
  StereoRenderer renderer(rig, test::straight_lane(12.0));
  const StereoFrame frame = renderer.render(RigPose{}, {KnownBox::make(rig)});
  // Bottom edge: the box stands on the road, Y = height_m gives v = 239.5 + 60 * 1.3 = 317.5.
  int inside = 0;
  for (int v = 0; v < rig.height; ++v) {
    for (int u = 0; u < rig.width; ++u) {
      const bool expected_inside = u >= 300 && u <= 340 && v >= 201 && v <= 317;
      const std::uint32_t id = frame.ids[at(frame, v, u)];
      ASSERT_EQ(id, expected_inside ? 42u : 0u) << "row " << v << " col " << u;
      if (expected_inside) {
        ++inside;
        ASSERT_NEAR(frame.depth[at(frame, v, u)], KnownBox::kDepth, 1e-5 * KnownBox::kDepth)
            << "row " << v << " col " << u;
      }
    }
  }
  EXPECT_EQ(inside, 41 * 117);
}

TEST(StereoRenderer, RightEyeSeesFrontoParallelBoxShiftedByDisparity) {
  // At Z = 10 m, disparity = 0.3 m * 600 px / 10 m = 18 px exactly: the right camera samples
  // the same surface points 18 columns further left, with the same footprint and lighting.
  const CameraRig rig;
  StereoRenderer renderer(rig, test::straight_lane(12.0));
  const StereoFrame frame = renderer.render(RigPose{}, {KnownBox::make(rig)});
  const int disparity = static_cast<int>(std::lround(rig.baseline_m * rig.focal_px / KnownBox::kDepth));
  ASSERT_EQ(disparity, 18);
  int max_difference = 0, textured = 0;
  std::uint8_t lo = 255, hi = 0;
  for (int v = 203; v <= 315; ++v) {
    for (int u = 302; u <= 338; ++u) {
      const int l = frame.left[at(frame, v, u)], r = frame.right[at(frame, v, u - disparity)];
      max_difference = std::max(max_difference, std::abs(l - r));
      lo = std::min<std::uint8_t>(lo, static_cast<std::uint8_t>(l));
      hi = std::max<std::uint8_t>(hi, static_cast<std::uint8_t>(l));
      ++textured;
    }
  }
  EXPECT_LE(max_difference, 1);
  EXPECT_GT(hi - lo, 40) << "the box face must carry texture";
  EXPECT_GT(textured, 3000);
}

TEST(StereoRenderer, SameFrameRendersToIdenticalBytes) {
  const CameraRig rig;
  const RigPose pose{0, -1.6, 0.02};
  StereoRenderer renderer(rig, test::town_street());
  const StereoFrame a = renderer.render(pose, test::town_traffic());
  renderer.render(RigPose{5, -1.6, 0.3}, {});  // something else in between
  const StereoFrame b = renderer.render(pose, test::town_traffic());
  StereoRenderer other(rig, test::town_street());
  const StereoFrame c = other.render(pose, test::town_traffic());
  for (const StereoFrame* f : {&b, &c}) {
    EXPECT_TRUE(a.left == f->left);
    EXPECT_TRUE(a.right == f->right);
    EXPECT_TRUE(a.ids == f->ids);
    EXPECT_EQ(0, std::memcmp(a.depth.data(), f->depth.data(), a.depth.size() * sizeof(float)));
  }
}

TEST(StereoRenderer, TownStreetShowsEveryShapeWithTexture) {
  const CameraRig rig;
  StereoRenderer renderer(rig, test::town_street());
  const StereoFrame frame = renderer.render(RigPose{0, -1.6, 0}, test::town_traffic());
  auto count = [&](std::uint32_t id) { return std::count(frame.ids.begin(), frame.ids.end(), id); };
  EXPECT_GT(count(1), 5000);   // vehicle right ahead
  EXPECT_GT(count(20), 50);    // pedestrian on the sidewalk
  EXPECT_GT(count(30), 50);    // pole
  EXPECT_GT(count(40), 500);   // box
  // The id image names only actors that exist.
  const auto actors = test::town_traffic();
  for (std::uint32_t id : frame.ids) {
    if (id == 0) continue;
    ASSERT_TRUE(std::any_of(actors.begin(), actors.end(), [&](const ActorBox& a) { return a.id == id; })) << id;
  }
}

// SGBM on a rendered textured scene, against b f / Z from the depth image.
TEST(StereoRenderer, SgbmDisparityAgreesWithRenderedDepth) {
  const CameraRig rig;
  StereoRenderer renderer(rig, test::town_street());
  std::vector<ActorBox> actors = test::town_traffic();
  ActorBox box;  // an obstacle in the ego lane at 9 m
  box.id = 99;
  box.shape = ActorShape::kBox;
  box.x = 9.0;
  box.y = -1.3;
  box.heading_rad = 0.2;
  box.length_m = 1.2;
  box.width_m = 1.2;
  box.height_m = 1.4;
  actors.push_back(box);
  const StereoFrame frame = renderer.render(RigPose{0, -1.6, 0}, actors);

  const cv::Mat left(rig.height, rig.width, CV_8UC1, const_cast<std::uint8_t*>(frame.left.data()));
  const cv::Mat right(rig.height, rig.width, CV_8UC1, const_cast<std::uint8_t*>(frame.right.data()));
  constexpr int kDisparities = 64, kBlock = 5;
  auto sgbm = cv::StereoSGBM::create(0, kDisparities, kBlock, 8 * kBlock * kBlock, 32 * kBlock * kBlock, 1, 0,
                                     10, 100, 2, cv::StereoSGBM::MODE_SGBM_3WAY);
  cv::Mat disparity;  // CV_16S, 4 fractional bits
  sgbm->compute(left, right, disparity);

  const std::string dir = std::string(PGT_BINARY_DIR) + "/render_test_output";
  std::filesystem::create_directories(dir);
  cv::imwrite(dir + "/sgbm_left.png", left);
  cv::imwrite(dir + "/sgbm_right.png", right);

  std::vector<double> errors;
  long box_pixels = 0, box_valid = 0;
  const double bf = rig.baseline_m * rig.focal_px;
  for (int v = 0; v < rig.height; ++v) {
    for (int u = kDisparities; u < rig.width; ++u) {  // SGBM cannot match the leftmost columns
      const float z = frame.depth[at(frame, v, u)];
      const short d16 = disparity.at<short>(v, u);
      const bool valid = d16 >= 0;  // invalid = (minDisparity - 1) * 16
      if (frame.ids[at(frame, v, u)] == box.id) {
        ++box_pixels;
        box_valid += valid;
      }
      if (!valid || !std::isfinite(z) || bf / z >= kDisparities) continue;
      errors.push_back(std::abs(d16 / 16.0 - bf / z));
    }
  }
  ASSERT_GT(errors.size(), 50000u);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  const double median = errors[errors.size() / 2];
  RecordProperty("median_abs_disparity_error_px", std::to_string(median));
  RecordProperty("box_valid_fraction", std::to_string(double(box_valid) / box_pixels));
  EXPECT_LT(median, 0.25);
  ASSERT_GT(box_pixels, 2000);
  EXPECT_GE(double(box_valid) / box_pixels, 0.90);
}

// --- No GL context: clear errors, no crash -------------------------------------------------

TEST(GlContextErrors, ImpossibleVersionRequestIsARenderError) {
  try {
    create_osmesa_context(GlContextOptions{9, 9});
    FAIL() << "OSMesa made a 9.9 context";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("9.9"), std::string::npos) << e.what();
  }
}

// A context as a broken driver would give it: it binds, but resolves no GL function.
class BrokenContext final : public GlContext {
 public:
  explicit BrokenContext(bool fail_make_current) : fail_make_current_(fail_make_current) {}
  void make_current() override {
    if (fail_make_current_) throw RenderError("BrokenContext: cannot make current");
  }
  Proc proc_address(const char*) const override { return nullptr; }
  std::string description() const override { return "a broken test context"; }

 private:
  bool fail_make_current_;
};

TEST(GlContextErrors, MissingGlFunctionsAreARenderErrorNamingTheFunction) {
  try {
    StereoRenderer renderer(CameraRig{}, World{}, std::make_unique<BrokenContext>(false));
    FAIL() << "renderer built without GL functions";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("glGetString"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("broken test context"), std::string::npos) << e.what();
  }
}

TEST(GlContextErrors, NullContextIsARenderError) {
  EXPECT_THROW(StereoRenderer(CameraRig{}, World{}, nullptr), RenderError);
}

TEST(StereoRenderer, InvalidRigAndActorsAreRejectedWithTheFieldName) {
  CameraRig rig;
  rig.focal_px = 0;
  try {
    StereoRenderer renderer(rig, World{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("focal_px"), std::string::npos);
  }
  StereoRenderer renderer(CameraRig{}, World{});
  ActorBox nameless;
  nameless.id = 0;
  EXPECT_THROW(renderer.render(RigPose{}, {nameless}), std::invalid_argument);
  // The renderer stays usable after a rejected frame.
  const StereoFrame frame = renderer.render(RigPose{}, {});
  EXPECT_TRUE(std::all_of(frame.depth.begin(), frame.depth.end(), [](float d) { return std::isinf(d); }));
}

}  // namespace
}  // namespace pgt::render
