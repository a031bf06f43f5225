// The Fig. 10 panel on hand-made grids: every cell colour where the layout says it is, and
// cuboids projected where the pinhole model puts them.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "evaluation/report/panels.h"

namespace pgt::eval {
namespace {

cv::Vec3b bgr(const cv::Scalar& s) {
  return {static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2])};
}

struct Scene {
  cv::Mat left = cv::Mat(480, 640, CV_8UC1, cv::Scalar(128));
  grid::MeasurementGrid measurement{grid::GridGeometry{}};
  grid::CellEstimates estimates;
  std::vector<recon::Cuboid> cuboids;
  std::vector<objects::Track> tracks;

  Scene() {
    estimates.resize(grid::GridGeometry{});
    const auto& g = estimates.geometry;
    // The left quarter of the grid is out of view.
    measurement.in_view.assign(static_cast<std::size_t>(g.cell_count()), 1);
    for (int row = 0; row < g.rows; ++row)
      for (int col = 0; col < 32; ++col) measurement.in_view[static_cast<std::size_t>(row * g.cols + col)] = 0;
    // A 5x5 block of incoming cells at row 150 (z = 15 m), column 64 (x = 0), and a static one.
    for (int dr = -2; dr <= 2; ++dr)
      for (int dc = -2; dc <= 2; ++dc) {
        const auto i = static_cast<std::size_t>((150 + dr) * g.cols + 64 + dc);
        estimates.occupancy[i] = 1.0f;
        estimates.label[i] = grid::SpeedLabel::kIncoming;
        measurement.occupied[i] = 1;
        const auto j = static_cast<std::size_t>((300 + dr) * g.cols + 100 + dc);
        estimates.occupancy[j] = 0.5f;
        estimates.label[j] = grid::SpeedLabel::kStatic;
      }
  }
  PanelInputs inputs() const { return {left, measurement, estimates, cuboids, tracks, {}, 42, 2.1}; }
};

TEST(Panel, LayoutKeepsTheGridAspectAndEvenSize) {
  const Scene scene;
  const PanelLayout l = panel_layout(scene.inputs());
  EXPECT_EQ(l.size.width % 2, 0);
  EXPECT_EQ(l.size.height % 2, 0);
  EXPECT_EQ(l.image.size(), cv::Size(640, 480));
  // 400 x 128 cells of 0.1 m at 1.2 px per cell: as tall as the image, 12.8 : 40 wide.
  EXPECT_EQ(l.labels.height, 480);
  EXPECT_EQ(l.labels.width, 154);
  EXPECT_EQ(l.measurement.size(), l.labels.size());
  EXPECT_EQ(l.occupancy.size(), l.labels.size());
  // Image on top, the three grid panels side by side below it, left to right.
  EXPECT_GT(l.measurement.y, l.image.y + l.image.height);
  EXPECT_LT(l.measurement.x + l.measurement.width, l.occupancy.x);
  EXPECT_LT(l.occupancy.x + l.occupancy.width, l.labels.x);
  const cv::Rect all(0, 0, l.size.width, l.size.height);
  for (const cv::Rect& r : {l.image, l.measurement, l.occupancy, l.labels}) EXPECT_EQ(r & all, r);
}

TEST(Panel, CellsAppearInTheirColours) {
  const Scene scene;
  const PanelInputs in = scene.inputs();
  const cv::Mat panel = make_panel(in);
  const PanelLayout l = panel_layout(in);
  ASSERT_EQ(panel.type(), CV_8UC3);
  ASSERT_EQ(panel.size(), l.size);
  auto at = [&](const cv::Rect& rect, int row, int col) { return panel.at<cv::Vec3b>(cell_centre(l, rect, row, col)); };

  // Speed labels: red incoming, black static, light grey free, darker where not in view.
  EXPECT_EQ(at(l.labels, 150, 64), cv::Vec3b(0, 0, 255));
  EXPECT_EQ(at(l.labels, 300, 100), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(at(l.labels, 200, 90), bgr(label_colour(grid::SpeedLabel::kFree)));
  EXPECT_NE(at(l.labels, 200, 10), bgr(label_colour(grid::SpeedLabel::kFree)));
  // Far cells are drawn at the top: row 150 (15 m) above the bottom third.
  EXPECT_LT(cell_centre(l, l.labels, 150, 64).y, l.labels.y + l.labels.height - l.labels.height / 3 + 5);
  EXPECT_GT(cell_centre(l, l.labels, 150, 64).y, l.labels.y + l.labels.height / 2);
  // Occupancy in grey levels.
  EXPECT_EQ(at(l.occupancy, 150, 64), cv::Vec3b(255, 255, 255));
  const cv::Vec3b half = at(l.occupancy, 300, 100);
  EXPECT_NEAR(half[0], 128, 1);
  EXPECT_EQ(at(l.occupancy, 200, 90), cv::Vec3b(0, 0, 0));
  // Measurement: obstacle white, free in view black, out of view shaded.
  EXPECT_EQ(at(l.measurement, 150, 64), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(at(l.measurement, 200, 90), cv::Vec3b(0, 0, 0));
  const cv::Vec3b hidden = at(l.measurement, 200, 10);
  EXPECT_GT(hidden[0], 40);
  EXPECT_LT(hidden[0], 200);
  // The red block appears nowhere else but the label panel's cells (plus the legend swatch).
  int red_in_labels = 0;
  for (int y = l.labels.y; y < l.labels.y + l.labels.height; ++y)
    for (int x = l.labels.x; x < l.labels.x + l.labels.width; ++x)
      if (panel.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 0, 255)) ++red_in_labels;
  EXPECT_NEAR(red_in_labels, 25 * 1.2 * 1.2, 12);
  // The camera image comes through unchanged away from overlays.
  EXPECT_EQ(panel.at<cv::Vec3b>(l.image.y + 300, l.image.x + 500), cv::Vec3b(128, 128, 128));
}

TEST(Panel, IsDeterministic) {
  const Scene scene;
  const cv::Mat a = make_panel(scene.inputs()), b = make_panel(scene.inputs());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

// A box 1.8 m wide, 1.5 m tall, 10-14 m ahead. With f = 600 px, the camera 1.3 m up and
// level, its near top edge projects to v = cy + 600 (1.3 - 1.5) / 10 = 227.5 and its near
// bottom edge to v = cy + 600 * 1.3 / 10 = 317.5, between u = cx -/+ 54.
recon::Cuboid box_ahead(bool moving_towards) {
  recon::Cuboid c;
  c.corners_xz = {Eigen::Vector2f(-0.9f, 10.0f), Eigen::Vector2f(0.9f, 10.0f), Eigen::Vector2f(0.9f, 14.0f),
                  Eigen::Vector2f(-0.9f, 14.0f)};
  c.centre_xz = Eigen::Vector2f(0.0f, 12.0f);
  c.bottom_y = 0.0f;
  c.top_y = 1.5f;
  if (moving_towards) {
    c.has_motion = true;
    c.speed_mps = 8.0f;
    c.orientation_deg = 270.0f;  // approaching
    c.source = recon::OrientationSource::kMotion;
  }
  return c;
}

TEST(Panel, CuboidsAreProjectedBoxes) {
  Scene scene;
  scene.cuboids = {box_ahead(false)};
  const PanelInputs in = scene.inputs();
  const cv::Mat panel = make_panel(in);
  const PanelLayout l = panel_layout(in);
  const double cx = in.camera.principal_u(), cy = in.camera.principal_v();
  // Static: black edge (with a white halo) along the near top and bottom edges at u = cx.
  auto dark_near = [&](double u, double v) {
    for (int dv = -1; dv <= 1; ++dv) {
      const cv::Vec3b p = panel.at<cv::Vec3b>(l.image.y + static_cast<int>(std::lround(v)) + dv,
                                               l.image.x + static_cast<int>(std::lround(u)));
      if (p[0] < 60 && p[1] < 60 && p[2] < 60) return true;
    }
    return false;
  };
  EXPECT_TRUE(dark_near(cx, cy - 600 * 0.2 / 10));
  EXPECT_TRUE(dark_near(cx, cy + 600 * 1.3 / 10));
  EXPECT_TRUE(dark_near(cx - 54, cy + 30));  // the left vertical edge
  EXPECT_FALSE(dark_near(cx, cy + 60));       // inside the box: the image
  EXPECT_FALSE(dark_near(cx - 80, cy + 30));  // outside it
}

TEST(Panel, MovingCuboidsTakeTheirLabelColour) {
  Scene scene;
  scene.cuboids = {box_ahead(true)};
  const PanelInputs in = scene.inputs();
  const cv::Mat panel = make_panel(in);
  const PanelLayout l = panel_layout(in);
  const double cx = in.camera.principal_u(), cy = in.camera.principal_v();
  int red = 0;
  for (int v = static_cast<int>(cy + 76); v <= static_cast<int>(cy + 80); ++v)
    for (int u = static_cast<int>(cx - 20); u <= static_cast<int>(cx + 20); ++u) {
      const cv::Vec3b p = panel.at<cv::Vec3b>(l.image.y + v, l.image.x + u);
      if (p[2] > 180 && p[0] < 90 && p[1] < 90) ++red;
    }
  EXPECT_GT(red, 20);  // the near bottom edge, 40 px of it in the window
}

TEST(Panel, CuboidBehindTheCameraIsClippedNotDrawnWrapped) {
  Scene scene;
  recon::Cuboid c = box_ahead(false);
  for (auto& corner : c.corners_xz) corner.y() -= 20.0f;  // 10 to 6 m behind the camera
  scene.cuboids = {c};
  Scene empty;
  const cv::Mat with = make_panel(scene.inputs()), without = make_panel(empty.inputs());
  const PanelLayout l = panel_layout(scene.inputs());
  EXPECT_EQ(cv::norm(with(l.image), without(l.image), cv::NORM_INF), 0.0);
}

TEST(Panel, MissingInputsAreLabelledAreas) {
  // No image, grids without cells.
  grid::MeasurementGrid measurement;
  measurement.occupied.clear();
  const grid::CellEstimates estimates;
  const PanelInputs in{cv::Mat(), measurement, estimates, {}, {}, {}, 0, 0.0};
  const cv::Mat panel = make_panel(in);
  const PanelLayout l = panel_layout(in);
  EXPECT_EQ(panel.size(), l.size);
  EXPECT_EQ(l.image.size(), cv::Size(640, 480));  // the camera's size
}

TEST(Panel, MismatchedGridsAreRejected) {
  Scene scene;
  grid::GridGeometry small;
  small.rows = 100;
  grid::MeasurementGrid other(small);
  EXPECT_THROW(make_panel({scene.left, other, scene.estimates, scene.cuboids, scene.tracks, {}, 0, 0.0}),
               std::invalid_argument);
  PanelInputs in = scene.inputs();
  in.left = cv::Mat(480, 640, CV_16UC1);
  EXPECT_THROW(make_panel(in), std::invalid_argument);
}

}  // namespace
}  // namespace pgt::eval
