#pragma once
// The synthetic "typical urban" scene of the tracker's benchmarks: two incoming and two outgoing
// cars, a parked car, four pedestrians and a wall, seen from an ego at 8 m/s for 40 frames of
// 50 ms through the stereo-like measurement of synthetic_world.h; a few percent of the cells are
// raw obstacles. Replayed in a loop by tracker_benchmarks and by the A/B comparison (ab/).
#include <random>
#include <vector>

#include "synthetic_world.h"

namespace pgt::grid::testing {

constexpr double kUrbanDt = 0.05;
constexpr int kUrbanFrames = 40;
constexpr double kUrbanEgoSpeed = 8.0;

inline std::vector<MeasurementGrid> urban_sequence(const GridGeometry& g) {
  std::mt19937 rng(17);
  std::vector<MeasurementGrid> frames;
  for (int k = 0; k < kUrbanFrames; ++k) {
    const double t = k * kUrbanDt, ego = kUrbanEgoSpeed * t;
    std::vector<Box> boxes = {
        {-2.0, 30.0 - (10.0 + 8.0) * t, 1.8, 4.4},  // incoming
        {-4.5, 38.0 - (12.0 + 8.0) * t, 1.8, 4.4},  // incoming
        {1.6, 12.0 + (10.0 - 8.0) * t, 1.8, 4.4},   // outgoing
        {1.8, 26.0 + (9.0 - 8.0) * t, 1.9, 4.6},    // outgoing
        {5.0, 20.0 - ego, 1.8, 4.2},                // parked
        {3.8 - 1.2 * t, 16.0 - ego, 0.6, 0.6},      // pedestrians
        {4.5 - 1.0 * t, 17.0 - ego, 0.6, 0.6},
        {-3.5, 22.0 - ego, 0.6, 0.6},
        {-3.0, 23.0 - ego, 0.6, 0.6},
        {6.0, 30.0 - ego, 0.3, 10.0},               // wall along the road
    };
    frames.push_back(stereo_measurement(g, boxes, {}, rng));
  }
  return frames;
}

}  // namespace pgt::grid::testing
