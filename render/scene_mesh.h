#pragma once

// Triangle soup for the renderer, built on the CPU from plain Eigen values (no GL here, so
// it is testable alone). Coordinates are relative to a scene origin (the world bounds'
// centre) so that float vertices keep sub-millimetre precision on large SUMO networks.

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "render/stereo_renderer.h"

namespace pgt::render::mesh {

// One vertex as the shaders read it (tightly packed, 36 bytes).
struct Vertex {
  float position[3];    // scene coordinates: world minus origin, z up, metres
  float texcoord[2];    // surface coordinates of the procedural texture, metres
  float albedo;         // mean grey in [0, 1], Lambert shading already applied
  float contrast;       // relative texture amplitude
  std::uint32_t seed;   // texture seed: different per surface kind, actor and face
  std::uint32_t id;     // written to the id image (0 = road, ground, sky)
};
static_assert(sizeof(Vertex) == 36, "Vertex must be tightly packed for the GL attribute layout");

// Heights of the road layers, metres. The road is at 0 (the ego origin is on it); markings
// sit 3 mm above it and the ground 2 cm below it, so coplanar layers never fight for depth
// (the gap is resolved by the float depth buffer out to far_m).
inline constexpr double kRoadZ = 0.0;
inline constexpr double kMarkingZ = 0.003;
inline constexpr double kGroundZ = -0.02;
inline constexpr double kSidewalkZ = 0.12;  // kerb height

// Texture seeds of the shared surfaces. Every road piece (lane or junction) uses the same
// seed and world texture coordinates, so overlapping pieces look identical wherever they meet.
inline constexpr std::uint32_t kRoadSeed = 0x52f1a3u;
inline constexpr std::uint32_t kGroundSeed = 0x9e1c07u;
inline constexpr std::uint32_t kSidewalkSeed = 0x3b77d2u;
inline constexpr std::uint32_t kKerbSeed = 0x6a5f19u;
inline constexpr std::uint32_t kMarkingSeed = 0xc4e288u;

// Lane markings, metres.
inline constexpr double kEdgeLineWidth = 0.15;
inline constexpr double kSeparatorWidth = 0.12;
inline constexpr double kDashLength = 3.0;
inline constexpr double kDashGap = 6.0;

using Polyline = std::vector<Eigen::Vector2d>;

// The polyline shifted sideways by `offset` (> 0: to the left of its direction), with
// mitred joints (miter length capped at 4x the offset). Consecutive duplicate points dropped.
Polyline offset_polyline(const Polyline& line, double offset);

// Ear-clipping triangulation of a simple polygon (either orientation, closing point optional).
// Indices refer to the input points. Falls back to a fan for what it cannot clip.
std::vector<std::array<int, 3>> triangulate_polygon(const Polyline& polygon);

// Polygon bounds of the world's ground (bounds grown by the margin, or the road's bounds).
Eigen::AlignedBox2d ground_bounds(const World& world);

// The static scene: scenery (solids, then fixtures), markings, sidewalks, road, junctions, ground
// (in that order, so that nearer layers are drawn first and hide the ones below early). Throws
// std::invalid_argument for scenery with id 0 or a height <= 0, a lane or junction point that is not
// finite or lies more than kMaxSceneExtentM from the origin, a lane width outside [0, 1000] m.
inline constexpr double kMaxSceneExtentM = 1.0e6;
std::vector<Vertex> build_static_scene(const World& world, const Eigen::Vector2d& origin);

// Appends one scenery solid: a wall per outline edge (texture coordinates: arc length along the
// outline, height) from kGroundZ to its height, and the roof (texture: scene x/y), each face seeded
// apart. Outlines with fewer than 3 distinct points add nothing. Throws as build_static_scene.
void append_solid(std::vector<Vertex>& out, const ScenerySolid& solid, const Eigen::Vector2d& origin);

// Appends one actor's triangles. Throws std::invalid_argument for id 0.
void append_actor(std::vector<Vertex>& out, const ActorBox& actor, const Eigen::Vector2d& origin);

// A deterministic 32-bit mix of a and b (for seeds and per-actor albedo).
std::uint32_t hash32(std::uint32_t a, std::uint32_t b);

}  // namespace pgt::render::mesh
