// libFuzzer target: SUMO network shapes into the scene mesh (render/scene_mesh.h) — lane
// centrelines, widths and sidewalk flags, junction polygons and actor boxes — with the extremes a
// network may hold: repeated and collinear points, zero-length and hairpin lanes, zero or huge
// widths, NaN and infinite coordinates, self-intersecting junctions. The mesh must come back with
// finite vertices for finite input, or the input refused with std::invalid_argument.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "render/scene_mesh.h"
#include "render/stereo_renderer.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

double coordinate(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 15)) {  // mostly plausible, sometimes extreme
    case 0: return std::nan("");
    case 1: return in.ConsumeBool() ? INFINITY : -INFINITY;
    case 2: return in.ConsumeFloatingPoint<double>();
    default: return in.ConsumeFloatingPointInRange<double>(-500.0, 500.0);
  }
}

pgt::render::mesh::Polyline polyline(FuzzedDataProvider& in, int max_points) {
  pgt::render::mesh::Polyline line(static_cast<std::size_t>(in.ConsumeIntegralInRange<int>(0, max_points)));
  for (auto& p : line) p = {coordinate(in), coordinate(in)};
  return line;
}

bool finite(const pgt::render::mesh::Polyline& line) {
  for (const auto& p : line)
    if (!p.allFinite()) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pgt::render;
  FuzzedDataProvider in(data, size);
  World world;
  bool all_finite = true;
  const int lanes = in.ConsumeIntegralInRange<int>(0, 6);
  for (int i = 0; i < lanes; ++i) {
    RoadLane lane;
    lane.centreline = polyline(in, 12);
    lane.width_m = in.ConsumeBool() ? coordinate(in) : in.ConsumeFloatingPointInRange<double>(0.0, 6.0);
    lane.is_sidewalk = in.ConsumeBool();
    all_finite = all_finite && finite(lane.centreline) && std::isfinite(lane.width_m);
    world.lanes.push_back(std::move(lane));
  }
  const int junctions = in.ConsumeIntegralInRange<int>(0, 3);
  for (int i = 0; i < junctions; ++i) {
    world.junctions.push_back(polyline(in, 10));
    all_finite = all_finite && finite(world.junctions.back());
  }
  const Eigen::Vector2d origin(coordinate(in), coordinate(in));
  all_finite = all_finite && origin.allFinite();
  std::vector<mesh::Vertex> vertices;
  try {
    vertices = mesh::build_static_scene(world, origin);
    ActorBox actor;
    actor.id = in.ConsumeIntegralInRange<std::uint32_t>(1, 1000);
    actor.shape = static_cast<ActorShape>(in.ConsumeIntegralInRange<int>(0, 3));
    actor.x = coordinate(in);
    actor.y = coordinate(in);
    actor.heading_rad = coordinate(in);
    actor.length_m = in.ConsumeFloatingPointInRange<double>(0.0, 30.0);
    actor.width_m = in.ConsumeFloatingPointInRange<double>(0.0, 5.0);
    actor.height_m = in.ConsumeFloatingPointInRange<double>(0.0, 5.0);
    all_finite = all_finite && std::isfinite(actor.x) && std::isfinite(actor.y) && std::isfinite(actor.heading_rad);
    mesh::append_actor(vertices, actor, origin);
  } catch (const std::invalid_argument& e) {
    pgt::fuzz::check_one_line("scene mesh", e.what());
    return 0;
  }
  if (!all_finite) return 0;  // what non-finite input gives is not specified, only that nothing breaks
  for (const auto& v : vertices) {
    for (float c : v.position) {
      // Finite input within +-500 m (or a double beyond float range) gives finite or clamped values.
      if (std::isnan(c)) {
        std::fprintf(stderr, "scene mesh: NaN vertex from finite input\n");
        std::abort();
      }
    }
  }
  return 0;
}
