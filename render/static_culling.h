#pragma once

// Drawing only the part of the static scene that can reach the image, without changing what is
// drawn: the static vertex buffer is cut into blocks of consecutive triangles, each with its
// bounding box, and a frame draws the blocks not wholly outside one clip plane, in buffer order.
// A block outside a clip plane has no fragment, so the image (grey, depth, ids, and which of two
// equal-depth surfaces wins, which depends on draw order) is the same as drawing everything; on a
// large network (a town, a motorway junction) most of it is beyond far_m or behind the camera.
// No GL here: tested against plain matrices.

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "render/scene_mesh.h"

namespace pgt::render::mesh {

struct StaticBlock {
  int first = 0;             // first vertex
  int count = 0;             // vertices (a multiple of 3)
  Eigen::AlignedBox3d box;   // of its vertices, scene coordinates
};

// Consecutive runs of triangles_per_block triangles (the last one shorter).
std::vector<StaticBlock> make_static_blocks(const std::vector<Vertex>& vertices, int triangles_per_block = 32);

// The vertex ranges (first, count) to draw for this clip transform (projection * view, GL clip
// space with glClipControl(.., GL_ZERO_TO_ONE): inside is -w <= x, y <= w and 0 <= z <= w), in
// buffer order, adjacent blocks merged. A block is left out only when all 8 corners of its box lie
// outside the same plane by a margin (1e-5 of the magnitude of the plane's terms), so float rounding
// in GL's own clipping cannot bring back a fragment.
std::vector<std::pair<int, int>> visible_runs(const std::vector<StaticBlock>& blocks,
                                              const Eigen::Matrix4d& clip_from_scene);

}  // namespace pgt::render::mesh
