// The front end on a frame from the OSMesa renderer (render/): road fit, obstacle cells of a
// box at known distance, and stereo-versus-ideal quality. tracker_stereo never links render,
// so this test lives with the evaluation, which has both.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "render/stereo_renderer.h"
#include "tracker/stereo/camera_model.h"
#include "tracker/stereo/front_end.h"
#include "evaluation/metrics/stereo_quality.h"

namespace pgt::stereo {
namespace {

struct Rendered {
  render::StereoFrame frame;
  cv::Mat left, right, depth;
};

// A straight 14 m wide road along +x (east); the ego at the origin heading east, so ego
// z = world x and ego x = −world y. A 1.6 m box with its front face at z = 11 m across
// x −1..1 m, a car 3 m to the right at 16–20.5 m, a pedestrian 2 m to the left at 8 m.
const Rendered& rendered() {
  static const Rendered r = [] {
    render::World world;
    render::RoadLane lane;
    lane.centreline = {Eigen::Vector2d(-10, 0), Eigen::Vector2d(200, 0)};
    lane.width_m = 14.0;
    world.lanes.push_back(lane);
    render::StereoRenderer renderer(render::CameraRig{}, world);
    const std::vector<render::ActorBox> actors = {
        {1, render::ActorShape::kBox, 12.0, 0.0, 0.0, 2.0, 2.0, 1.6},
        {2, render::ActorShape::kVehicle, 18.25, -3.0, 0.0, 4.5, 1.8, 1.5},
        {3, render::ActorShape::kPedestrian, 8.0, 2.0, 0.0, 0.3, 0.5, 1.75},
    };
    Rendered out;
    out.frame = renderer.render(render::RigPose{}, actors);
    auto wrap = [&](auto& data, int type) { return cv::Mat(out.frame.height, out.frame.width, type, data.data()); };
    out.left = wrap(out.frame.left, CV_8UC1);
    out.right = wrap(out.frame.right, CV_8UC1);
    out.depth = wrap(out.frame.depth, CV_32FC1);
    return out;
  }();
  return r;
}

FrameResult run(Sensor sensor) {
  StereoConfig config;
  config.sensor = sensor;
  StereoFrontEnd front_end(StereoCamera{}, config);
  return front_end.process(SensorImages{rendered().left, rendered().right, rendered().depth});
}

TEST(RenderedFrame, RoadFitFindsTheRig) {
  const FrameResult result = run(Sensor::kStereo);
  ASSERT_TRUE(result.road.fitted);
  EXPECT_NEAR(result.road.camera_height_m(StereoCamera{}), 1.3, 0.03);
  EXPECT_NEAR(result.road.camera_pitch_deg(StereoCamera{}), 0.0, 0.2);
}

TEST(RenderedFrame, BoxFaceCellsAtTheirDistanceAndStereoMatchesIdeal) {
  const FrameResult stereo = run(Sensor::kStereo);
  const FrameResult ideal = run(Sensor::kIdeal);
  // Face at z = 11.0 m: rows 109/110 (cell edge), ±σ of eq. 15 at 0.5 px (0.34 m = 3 rows).
  int found = 0;
  for (int col = 55; col <= 72; ++col) {
    bool hit = false;
    for (int row = 106; row <= 113; ++row) hit |= stereo.grid.is_occupied(row, col);
    found += hit;
  }
  EXPECT_GE(found, 16) << "of the face's 18 inner columns";
  const auto quality = eval::measurement_quality(stereo.grid, ideal.grid, StereoCamera{});
  for (const auto& b : quality.bands) {
    std::printf("rendered band %2.0f-%2.0f m: precision %.3f (%d/%d) recall %.3f (%d/%d)\n", b.band.z_min_m,
                b.band.z_max_m, b.precision, b.measured_matched, b.measured_cells, b.recall, b.reference_matched,
                b.reference_cells);
  }
  EXPECT_GE(quality.bands[0].precision, 0.9);
  EXPECT_GE(quality.bands[0].recall, 0.8);
  EXPECT_GE(quality.bands[1].precision, 0.9);
  EXPECT_GE(quality.bands[1].recall, 0.8);
}

}  // namespace
}  // namespace pgt::stereo
