// The camera faults (render/sensor_faults.h, CameraRig::right_rotation, RigPose::pitch_deg), each
// measured on a synthetic image or a rendered analytic scene against its closed form.
#include "render/sensor_faults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "render/stereo_renderer.h"
#include "tests/render/test_scenes.h"

namespace pgt::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kQuantisation = 1.0 / 12.0;  // variance of rounding to whole grey levels, grey^2

StereoFrame uniform_frame(const CameraRig& rig, std::uint8_t left, std::uint8_t right) {
  StereoFrame f;
  f.width = rig.width;
  f.height = rig.height;
  const auto n = static_cast<std::size_t>(rig.width * rig.height);
  f.left.assign(n, left);
  f.right.assign(n, right);
  f.depth.assign(n, 10.0f);
  f.ids.assign(n, 0);
  return f;
}

struct Moments {
  double mean = 0, std = 0;
  std::size_t n = 0;
};

Moments moments(const std::vector<std::uint8_t>& image, int width, int u0, int u1, int v0, int v1) {
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (int v = v0; v < v1; ++v)
    for (int u = u0; u < u1; ++u) {
      const double x = image[static_cast<std::size_t>(v * width + u)];
      sum += x, sum2 += x * x, ++n;
    }
  const double mean = sum / static_cast<double>(n);
  return {mean, std::sqrt(sum2 / static_cast<double>(n) - mean * mean), n};
}

// The standard deviation of a sample std of n Gaussian values: sigma / sqrt(2 n).
double std_error_of_std(double sigma, std::size_t n) { return sigma / std::sqrt(2.0 * static_cast<double>(n)); }

TEST(ImageFaults, OffByDefaultAndRejectsOutOfRangeValues) {
  EXPECT_FALSE(ImageFaults{}.any());
  EXPECT_FALSE(validate(ImageFaults{}).has_value());
  auto text = [](const ImageFaults& faults) { return validate(faults) ? validate(faults)->text() : std::string(); };
  ImageFaults f;
  f.vignetting = 1.5;
  EXPECT_EQ(text(f), "ImageFaults.vignetting: must be in [0, 1]");
  f = {};
  f.right_gain = 0;
  EXPECT_EQ(text(f), "ImageFaults.right_gain: must be > 0");
  f = {};
  f.read_noise_grey = -1;
  EXPECT_EQ(text(f), "ImageFaults.read_noise_grey: must be >= 0");
  CameraRig rig;
  StereoFrame frame = uniform_frame(rig, 100, 100);
  EXPECT_THROW(apply_image_faults(f, rig, 1, frame), std::invalid_argument);
}

TEST(ImageFaults, ReadNoiseHasTheSetStdOnAUniformPatch) {
  CameraRig rig;
  for (const double sigma : {1.0, 3.0, 8.0}) {
    StereoFrame frame = uniform_frame(rig, 100, 120);
    ImageFaults f;
    f.read_noise_grey = sigma;
    apply_image_faults(f, rig, 7, frame);
    for (const auto* image : {&frame.left, &frame.right}) {
      const Moments m = moments(*image, rig.width, 0, rig.width, 0, rig.height);
      const double expected = std::sqrt(sigma * sigma + kQuantisation);
      EXPECT_NEAR(m.std, expected, 5 * std_error_of_std(expected, m.n) + 0.01) << sigma;
      EXPECT_NEAR(m.mean, image == &frame.left ? 100.0 : 120.0, 5 * expected / std::sqrt(static_cast<double>(m.n)));
    }
    EXPECT_EQ(frame.depth, uniform_frame(rig, 0, 0).depth);  // the truth is not touched
  }
}

TEST(ImageFaults, ShotNoiseVarianceIsSignalOverGain) {
  // Left half at 36 grey, right half at 196: with g = 4 electrons per grey level the shot noise
  // has std sqrt(I / g) = 3 and 7 grey levels.
  CameraRig rig;
  StereoFrame frame = uniform_frame(rig, 0, 0);
  for (int v = 0; v < rig.height; ++v)
    for (int u = 0; u < rig.width; ++u) frame.left[static_cast<std::size_t>(v * rig.width + u)] = u < rig.width / 2 ? 36 : 196;
  ImageFaults f;
  f.shot_noise_e_per_grey = 4;
  f.read_noise_grey = 2;
  apply_image_faults(f, rig, 11, frame);
  // 8 columns from the seam: no mixing (blur is off, but keep away from it anyway).
  const Moments dark = moments(frame.left, rig.width, 0, rig.width / 2 - 8, 0, rig.height);
  const Moments bright = moments(frame.left, rig.width, rig.width / 2 + 8, rig.width, 0, rig.height);
  const double dark_std = std::sqrt(36.0 / 4 + 4 + kQuantisation), bright_std = std::sqrt(196.0 / 4 + 4 + kQuantisation);
  EXPECT_NEAR(dark.std, dark_std, 5 * std_error_of_std(dark_std, dark.n) + 0.01);
  EXPECT_NEAR(bright.std, bright_std, 5 * std_error_of_std(bright_std, bright.n) + 0.01);
  EXPECT_NEAR(dark.mean, 36, 0.05);
  EXPECT_NEAR(bright.mean, 196, 0.05);
}

TEST(ImageFaults, NoiseRepeatsWithTheSeedAndDiffersBetweenSeedsAndEyes) {
  CameraRig rig;
  ImageFaults f;
  f.read_noise_grey = 2;
  StereoFrame a = uniform_frame(rig, 100, 100), b = a, c = a;
  apply_image_faults(f, rig, 5, a);
  apply_image_faults(f, rig, 5, b);
  apply_image_faults(f, rig, 6, c);
  EXPECT_EQ(a.left, b.left);
  EXPECT_EQ(a.right, b.right);
  EXPECT_NE(a.left, c.left);
  EXPECT_NE(a.left, a.right);  // two sensors, two independent noises
}

// The spread of a blurred step edge: its derivative along the row is the kernel itself, whose
// variance is sigma^2.
double edge_spread_variance(const std::vector<float>& row) {
  double weight = 0, mean = 0, second = 0;
  for (std::size_t i = 0; i + 1 < row.size(); ++i) {
    const double d = row[i + 1] - row[i], x = static_cast<double>(i) + 0.5;
    weight += d, mean += d * x, second += d * x * x;
  }
  mean /= weight;
  return second / weight - mean * mean;
}

TEST(ImageFaults, BlurSpreadsAnEdgeByTheGaussiansVariance) {
  const int width = 200, height = 20;
  for (const double sigma : {0.8, 1.5, 3.0}) {
    std::vector<float> image(static_cast<std::size_t>(width * height));
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) image[static_cast<std::size_t>(v * width + u)] = u < 100 ? 40.0f : 220.0f;
    gaussian_blur(image, width, height, sigma);
    const std::vector<float> row(image.begin() + 10 * width, image.begin() + 11 * width);
    EXPECT_NEAR(edge_spread_variance(row), sigma * sigma, 0.005 * sigma * sigma) << sigma;
    EXPECT_NEAR(row[99] + row[100], 260.0, 1e-3);  // symmetric about the edge, level sides kept
    EXPECT_FLOAT_EQ(row[0], 40.0f);
    EXPECT_FLOAT_EQ(row[199], 220.0f);
  }
}

TEST(ImageFaults, BlurOnTheGreyImagesMatchesTheErfProfile) {
  // A vertical step edge 40 -> 220 through apply_image_faults: the 10-90 % rise of the blurred
  // edge, 2 * 1.2816 sigma for a Gaussian, within the rounding to whole grey levels.
  CameraRig rig;
  StereoFrame frame = uniform_frame(rig, 0, 0);
  for (int v = 0; v < rig.height; ++v)
    for (int u = 0; u < rig.width; ++u) {
      const std::size_t p = static_cast<std::size_t>(v * rig.width + u);
      frame.left[p] = frame.right[p] = u < 320 ? 40 : 220;
    }
  ImageFaults f;
  f.blur_sigma_px = 2.5;
  apply_image_faults(f, rig, 1, frame);
  auto crossing = [&](double level) {  // column where the row rises through `level`, interpolated
    const std::uint8_t* row = frame.left.data() + 100 * rig.width;
    for (int u = 0; u + 1 < rig.width; ++u)
      if (row[u] < level && row[u + 1] >= level) return u + (level - row[u]) / (row[u + 1] - row[u]);
    return -1.0;
  };
  const double rise = crossing(40 + 0.9 * 180) - crossing(40 + 0.1 * 180);
  EXPECT_NEAR(rise, 2 * 1.2816 * 2.5, 0.25);
  EXPECT_EQ(frame.left, frame.right);  // no gain or noise: both eyes the same
}

TEST(ImageFaults, VignettingFallsOffAsCosineToTheFourth) {
  CameraRig rig;  // 640 x 480, f = 600 px, principal point at the centre
  for (const double s : {0.3, 1.0}) {
    StereoFrame frame = uniform_frame(rig, 200, 200);
    ImageFaults f;
    f.vignetting = s;
    apply_image_faults(f, rig, 1, frame);
    auto expected = [&](int u, int v) {  // independent of vignetting_factor: the angle itself
      const double theta = std::atan(std::hypot(u - 319.5, v - 239.5) / 600.0);
      return 200.0 * (1 - s + s * std::pow(std::cos(theta), 4));
    };
    auto at = [&](int u, int v) { return static_cast<double>(frame.left[static_cast<std::size_t>(v * rig.width + u)]); };
    for (const auto& [u, v] : std::vector<std::pair<int, int>>{{0, 0}, {639, 479}, {0, 240}, {320, 0}, {319, 239}, {500, 100}})
      EXPECT_NEAR(at(u, v), expected(u, v), 0.5) << u << "," << v;
    // The corner against the centre: 1 - s + s cos^4(atan(399.3 / 600)) = 1 - 0.5197 s.
    EXPECT_NEAR(at(0, 0) / at(319, 239), 1 - 0.5197 * s, 0.005);
    EXPECT_EQ(frame.left, frame.right);
  }
}

// --- Rendered faults -----------------------------------------------------------------------

// A textured wall 30 m wide and 10 m tall facing the ego (at the origin, heading east), its face
// at x = 15 m: disparity b f / 15 = 12 px everywhere on it.
std::vector<ActorBox> wall_ahead() { return {{1, ActorShape::kBox, 15.5, 0.0, 0.0, 1.0, 30.0, 10.0}}; }
constexpr double kWallDepth = 15.0;

// Where the patch of `from` centred at (u, v) sits in `to`, to a fraction of a pixel: the
// smallest sum of squared differences over whole shifts, refined by a parabola in each axis.
std::pair<double, double> find_patch(const std::vector<std::uint8_t>& from, const std::vector<std::uint8_t>& to, int width,
                                     int u, int v, int max_du, int max_dv) {
  const int half = 20;
  auto ssd = [&](int du, int dv) {
    double sum = 0;
    for (int y = -half; y <= half; ++y)
      for (int x = -half; x <= half; ++x) {
        const double d = static_cast<double>(from[static_cast<std::size_t>((v + y) * width + u + x)]) -
                         to[static_cast<std::size_t>((v + y + dv) * width + u + x + du)];
        sum += d * d;
      }
    return sum;
  };
  int best_du = 0, best_dv = 0;
  double best = ssd(0, 0);
  for (int dv = -max_dv; dv <= max_dv; ++dv)
    for (int du = -max_du; du <= max_du; ++du)
      if (const double e = ssd(du, dv); e < best) best = e, best_du = du, best_dv = dv;
  auto vertex = [](double a, double b, double c) { return 0.5 * (a - c) / (a - 2 * b + c); };
  const double fu = vertex(ssd(best_du - 1, best_dv), best, ssd(best_du + 1, best_dv));
  const double fv = vertex(ssd(best_du, best_dv - 1), best, ssd(best_du, best_dv + 1));
  return {best_du + fu, best_dv + fv};
}

struct Rendered {
  StereoFrame clean, faulty;
};

Rendered render_wall(const RightCameraRotation& rotation, double body_pitch_deg = 0) {
  CameraRig rig;
  StereoRenderer clean(rig, test::straight_lane(12.0));
  rig.right_rotation = rotation;
  StereoRenderer faulty(rig, test::straight_lane(12.0));
  RigPose pose;
  const StereoFrame a = clean.render(pose, wall_ahead());
  pose.pitch_deg = body_pitch_deg;
  return {a, faulty.render(pose, wall_ahead())};
}

TEST(RectificationError, RightPitchGivesTheClosedFormVerticalDisparity) {
  // A right camera tilted down by theta: a point at left-image row offset y = v - cy appears in
  // the right image at f tan(atan(y / f) - theta) (rotation about the camera's x axis changes only
  // the ray's elevation), i.e. about -f tan(theta) rows near the centre.
  const double f = 600, theta = 1.0 * kPi / 180;
  const Rendered r = render_wall({1.0, 0, 0});
  EXPECT_EQ(r.faulty.left, r.clean.left);  // the left camera and the truth are not moved
  EXPECT_EQ(r.faulty.depth, r.clean.depth);
  EXPECT_EQ(r.faulty.ids, r.clean.ids);
  for (const int v : {120, 200}) {
    const auto [du, dv] = find_patch(r.faulty.left, r.faulty.right, 640, 320, v, 30, 20);
    const double y = v - 239.5;
    EXPECT_NEAR(dv, f * std::tan(std::atan(y / f) - theta) - y, 0.25) << v;
    EXPECT_NEAR(dv, -f * std::tan(theta), 0.6) << v;
    EXPECT_NEAR(-du, 0.30 * f / kWallDepth, 0.5) << v;  // the disparity is about unchanged
  }
  // Without the error the pair is rectified: no vertical disparity.
  const auto [du0, dv0] = find_patch(r.clean.left, r.clean.right, 640, 320, 200, 30, 20);
  EXPECT_NEAR(dv0, 0, 0.15);
  EXPECT_NEAR(-du0, 0.30 * f / kWallDepth, 0.25);
}

TEST(RectificationError, RightRollTiltsTheRowsByTheAngle) {
  // Roll phi about the optical axis maps right-image offsets (x, y) to (x cos phi + y sin phi,
  // -x sin phi + y cos phi): the vertical disparity at column offset x is about -x sin phi.
  const double phi = 1.5 * kPi / 180;
  const Rendered r = render_wall({0, 0, 1.5});
  for (const int u : {120, 320, 520}) {
    const int v = 180;
    const auto [du, dv] = find_patch(r.faulty.left, r.faulty.right, 640, u, v, 30, 20);
    // The clean right image sees the wall's point at (x - d, y); the rolled one maps it on.
    const double d = 0.30 * 600 / kWallDepth, x = u - 319.5 - d, y = v - 239.5;
    const double xr = x * std::cos(phi) + y * std::sin(phi), yr = -x * std::sin(phi) + y * std::cos(phi);
    EXPECT_NEAR(dv, yr - y, 0.3) << u;
    EXPECT_NEAR(du, xr - (u - 319.5), 0.3) << u;
  }
}

TEST(RectificationError, RightYawShiftsTheDisparityByFTan) {
  // Yaw psi about the camera's y axis: x_R = f tan(atan(x / f) - psi), so near the centre every
  // disparity grows by about f tan psi.
  const double f = 600, psi = 0.8 * kPi / 180;
  const Rendered r = render_wall({0, 0.8, 0});
  const auto [du, dv] = find_patch(r.faulty.left, r.faulty.right, 640, 320, 200, 40, 10);
  const double x_clean = 320 - 319.5 - 0.30 * f / kWallDepth;
  EXPECT_NEAR(du, f * std::tan(std::atan(x_clean / f) - psi) - (320 - 319.5), 0.3);
  EXPECT_NEAR(-du - 0.30 * f / kWallDepth, f * std::tan(psi), 0.4);
  EXPECT_NEAR(dv, 0, 0.3);
}

TEST(BodyPitch, PosePitchTiltsBothCamerasAsTheRigsPitchDoes) {
  // The body's pitch adds to the rig's: rendering with pose pitch p equals a rig pitched by p,
  // to the byte, and the frame records it for the truth's reprojection.
  CameraRig rig;
  StereoRenderer level(rig, test::straight_lane(12.0));
  rig.pitch_deg = 1.5;
  StereoRenderer pitched(rig, test::straight_lane(12.0));
  RigPose pose;
  const StereoFrame expected = pitched.render(pose, wall_ahead());
  pose.pitch_deg = 1.5;
  const StereoFrame got = level.render(pose, wall_ahead());
  EXPECT_EQ(got.left, expected.left);
  EXPECT_EQ(got.right, expected.right);
  EXPECT_EQ(got.depth, expected.depth);
  EXPECT_DOUBLE_EQ(got.body_pitch_deg, 1.5);
  EXPECT_DOUBLE_EQ(expected.body_pitch_deg, 0.0);
  // And the image moves up by f tan(pitch) near the centre (both eyes: no vertical disparity).
  const StereoFrame flat = level.render(RigPose{}, wall_ahead());
  const auto [du, dv] = find_patch(flat.left, got.left, 640, 320, 200, 5, 25);
  EXPECT_NEAR(dv, 600 * std::tan(std::atan((200 - 239.5) / 600) - 1.5 * kPi / 180) - (200 - 239.5), 0.25);
  EXPECT_NEAR(du, 0, 0.2);
}

TEST(ImageFaults, RightGainIsTheRatioOfMeansOnARenderedFrameAndTheTruthStays) {
  CameraRig rig;
  StereoRenderer renderer(rig, test::town_street());
  const StereoFrame clean = renderer.render(RigPose{0, -1.6, 0}, test::town_traffic());
  StereoFrame faulty = clean;
  ImageFaults f;
  f.right_gain = 0.8;
  f.right_offset_grey = 10;
  apply_image_faults(f, rig, 3, faulty);
  EXPECT_EQ(faulty.left, clean.left);
  const Moments before = moments(clean.right, rig.width, 0, rig.width, 0, rig.height);
  const Moments after = moments(faulty.right, rig.width, 0, rig.width, 0, rig.height);
  EXPECT_NEAR((after.mean - 10) / before.mean, 0.8, 0.005);
  EXPECT_NEAR(after.std / before.std, 0.8, 0.01);

  // Every fault at once changes both grey images and nothing of the truth.
  f.read_noise_grey = 2, f.shot_noise_e_per_grey = 10, f.blur_sigma_px = 1, f.vignetting = 0.5;
  StereoFrame all = clean;
  apply_image_faults(f, rig, 3, all);
  EXPECT_NE(all.left, clean.left);
  EXPECT_NE(all.right, clean.right);
  EXPECT_EQ(all.depth, clean.depth);
  EXPECT_EQ(all.ids, clean.ids);
}

}  // namespace
}  // namespace pgt::render
