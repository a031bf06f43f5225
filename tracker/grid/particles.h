#pragma once
// A particle of the paper's world model (section III): position and speed, plus the journal
// version's age. Packed in 24 bytes; the tracker keeps them sorted by cell.
#include <cstdint>

namespace pgt::grid {

struct Particle {
  float x_m = 0, z_m = 0;      // position in the ego frame (continuous, not snapped to cells)
  float vx_mps = 0, vz_mps = 0;  // ground velocity in ego axes
  std::uint32_t age = 0;       // cycles survived since initialisation
  std::int32_t cell = -1;      // linear cell index after prediction; -1 outside the grid
};
static_assert(sizeof(Particle) == 24, "Particle is meant to stay packed");

}  // namespace pgt::grid
