// libFuzzer target: the tracker (tracker/grid) fed random measurement grids and odometry — frames
// of random occupancy and visibility, speeds and yaw rates from zero to absurd (and NaN, infinite,
// negative or zero dt, which the tracker refuses with std::invalid_argument), on a small grid so
// that an input runs in milliseconds. Every cell estimate must stay finite, occupancy in [0, 1].
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "tracker/grid/particle_grid.h"
#include "tracker/grid/tracker_config.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

double odometry_value(FuzzedDataProvider& in, double plausible) {
  switch (in.ConsumeIntegralInRange<int>(0, 19)) {
    case 0: return std::nan("");
    case 1: return in.ConsumeBool() ? INFINITY : -INFINITY;
    case 2: return in.ConsumeFloatingPoint<double>();      // anything a double holds
    case 3: return in.ConsumeFloatingPointInRange<double>(-1e6, 1e6);
    default: return in.ConsumeFloatingPointInRange<double>(-plausible, plausible);
  }
}

[[noreturn]] void finding(const std::string& what, int frame, int cell, double value) {
  std::fprintf(stderr, "tracker: %s at frame %d cell %d: %g\n", what.c_str(), frame, cell, value);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace pgt::grid;
  FuzzedDataProvider in(data, size);
  TrackerConfig config;
  config.grid.rows = in.ConsumeIntegralInRange<int>(1, 24);
  config.grid.cols = in.ConsumeIntegralInRange<int>(1, 16);
  config.grid.cell_size_m = in.ConsumeFloatingPointInRange<double>(0.05, 1.0);
  config.grid.x_min_m = -0.5 * config.grid.cols * config.grid.cell_size_m;
  config.particles_per_cell = in.ConsumeIntegralInRange<int>(1, 20);
  config.seed = in.ConsumeIntegral<std::uint64_t>();
  static const char* kModels[] = {"seed", "journal", "noise_aware"};
  if (auto e = tracker_parameters().set(config, "tracker.model", kModels[in.ConsumeIntegralInRange<int>(0, 2)]))
    finding(e->text().c_str(), -1, -1, 0);
  if (validate(config)) return 0;  // a configuration `pgt run` would refuse
  std::unique_ptr<ParticleGrid> tracker;
  Rng rng(config.seed);
  try {
    tracker = std::make_unique<ParticleGrid>(config, rng);
  } catch (const std::invalid_argument& e) {
    finding(e.what(), -1, -1, 0);  // validate() passed it
  }
  const int frames = in.ConsumeIntegralInRange<int>(1, 8);
  for (int frame = 0; frame < frames; ++frame) {
    MeasurementGrid measurement(config.grid);
    const int density = in.ConsumeIntegralInRange<int>(0, 100);  // percent of occupied cells
    for (auto& cell : measurement.occupied) cell = in.ConsumeIntegralInRange<int>(0, 99) < density ? 1 : 0;
    if (in.ConsumeBool()) {
      measurement.in_view.resize(measurement.occupied.size());
      for (auto& cell : measurement.in_view) cell = in.ConsumeBool() ? 1 : 0;
    }
    Odometry odometry;
    odometry.speed_mps = odometry_value(in, 40.0);
    odometry.yaw_rate_rps = odometry_value(in, 2.0);
    odometry.dt_s = in.ConsumeBool() ? odometry_value(in, 0.2) : 0.05;
    const bool valid = std::isfinite(odometry.speed_mps) && std::isfinite(odometry.yaw_rate_rps) &&
                       std::isfinite(odometry.dt_s) && odometry.dt_s > 0;
    try {
      const CellEstimates& estimates = tracker->step(measurement, odometry);
      if (!valid) finding("non-finite or non-positive odometry accepted", frame, -1, odometry.dt_s);
      for (std::size_t cell = 0; cell < estimates.occupancy.size(); ++cell) {
        const int c = static_cast<int>(cell);
        const float p = estimates.occupancy[cell];
        if (!(p >= 0 && p <= 1)) finding("occupancy outside [0, 1]", frame, c, p);
        if (estimates.has_velocity[cell] && !(std::isfinite(estimates.vx[cell]) && std::isfinite(estimates.vz[cell])))
          finding("non-finite cell speed", frame, c, estimates.vx[cell]);
        if (estimates.has_velocity[cell] && !(estimates.var_vx[cell] >= 0 && estimates.var_vz[cell] >= 0))
          finding("negative or NaN speed variance", frame, c, estimates.var_vx[cell]);
      }
    } catch (const std::invalid_argument& e) {
      if (valid) finding("valid odometry refused", frame, -1, odometry.speed_mps);
      pgt::fuzz::check_one_line("tracker odometry", e.what());
    }
  }
  return 0;
}
