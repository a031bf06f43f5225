// Culling of the static scene's blocks (render/static_culling.h) against a pinhole camera's clip
// space built as the renderer builds it: blocks behind the camera, beyond the far plane or wholly
// beside the view are left out; anything that reaches into the view, however little, is drawn, in
// buffer order, adjacent blocks merged.
#include "render/static_culling.h"

#include <gtest/gtest.h>

namespace pgt::render::mesh {
namespace {

// Camera at (0, 0, 1.3) looking along +x (z up), 640 x 480, f = 600 px, near 0.05 m, far 200 m,
// reversed depth with GL_ZERO_TO_ONE (render/stereo_renderer.cpp: projection, view_projection).
Eigen::Matrix4d clip_from_scene() {
  const double w = 640, h = 480, f = 600, n = 0.05, F = 200;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2 * f / w;
  P(0, 2) = 2 * (0.5 * (w - 1) + 0.5) / w - 1;
  P(1, 1) = 2 * f / h;
  P(1, 2) = 2 * (0.5 * (h - 1) + 0.5) / h - 1;
  P(2, 2) = -n / (F - n);
  P(2, 3) = n * F / (F - n);
  P(3, 2) = 1;
  Eigen::Matrix3d camera_to_world;
  camera_to_world.col(0) = Eigen::Vector3d(0, -1, 0);  // right
  camera_to_world.col(1) = Eigen::Vector3d(0, 0, -1);  // down
  camera_to_world.col(2) = Eigen::Vector3d(1, 0, 0);   // forward
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.topLeftCorner<3, 3>() = camera_to_world.transpose();
  V.topRightCorner<3, 1>() = -camera_to_world.transpose() * Eigen::Vector3d(0, 0, 1.3);
  return P * V;
}

// One triangle per block, spanning the given corners (z 0).
std::vector<Vertex> triangles(const std::vector<std::array<Eigen::Vector2d, 2>>& boxes) {
  std::vector<Vertex> out;
  for (const auto& b : boxes) {
    for (const Eigen::Vector2d& p : {b[0], Eigen::Vector2d(b[1].x(), b[0].y()), b[1]}) {
      Vertex v{};
      v.position[0] = static_cast<float>(p.x());
      v.position[1] = static_cast<float>(p.y());
      out.push_back(v);
    }
  }
  return out;
}

TEST(StaticBlocks, ConsecutiveTrianglesWithTheirBounds) {
  const auto v = triangles({{{{0, 0}, {1, 1}}}, {{{2, 2}, {3, 5}}}, {{{-4, 1}, {0, 2}}}});
  const auto blocks = make_static_blocks(v, 2);
  ASSERT_EQ(blocks.size(), 2u);
  EXPECT_EQ(blocks[0].first, 0);
  EXPECT_EQ(blocks[0].count, 6);
  EXPECT_EQ(blocks[1].first, 6);
  EXPECT_EQ(blocks[1].count, 3);
  EXPECT_EQ(blocks[0].box.min(), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(blocks[0].box.max(), Eigen::Vector3d(3, 5, 0));
  EXPECT_EQ(blocks[1].box.min(), Eigen::Vector3d(-4, 1, 0));
}

TEST(VisibleRuns, OnlyBlocksWhollyOutsideOnePlaneAreLeftOut) {
  const auto v = triangles({
      {{{5, -1}, {10, 1}}},        // 0: ahead: drawn
      {{{12, -1}, {20, 1}}},       // 1: ahead: drawn, merged with 0
      {{{-30, -1}, {-5, 1}}},      // 2: behind the camera: out
      {{{250, -1}, {400, 1}}},     // 3: beyond far (200 m): out
      {{{10, 50}, {20, 60}}},      // 4: wholly left of the 56° view: out
      {{{-50, -1}, {300, 1}}},     // 5: from behind to beyond far, through the view: drawn
      {{{199.5, -1}, {260, 1}}},   // 6: just reaching inside the far plane: drawn
      {{{10, 8.5}, {20, 9}}},      // 7: only its far corner (20, 8.5) inside the left edge (0.533 x 20 = 10.7 m): drawn
  });
  const auto runs = visible_runs(make_static_blocks(v, 1), clip_from_scene());
  const std::vector<std::pair<int, int>> expected = {{0, 6}, {15, 9}};  // 5, 6, 7 merged
  EXPECT_EQ(runs, expected);
}

TEST(VisibleRuns, ThePlaneAboveAndBelowTheView) {
  // A block 3 m above the ground 5 m ahead is above the 21.8° half-height of the view; the same
  // block 30 m ahead is inside it.
  std::vector<Vertex> v;
  for (const double x : {5.0, 30.0})
    for (int k = 0; k < 3; ++k) {
      Vertex p{};
      p.position[0] = static_cast<float>(x + 0.1 * k);
      p.position[1] = static_cast<float>(0.1 * (k == 2));
      p.position[2] = 4.3f + 0.01f * static_cast<float>(k);
      v.push_back(p);
    }
  const std::vector<std::pair<int, int>> expected = {{3, 3}};
  EXPECT_EQ(visible_runs(make_static_blocks(v, 1), clip_from_scene()), expected);
}

}  // namespace
}  // namespace pgt::render::mesh
