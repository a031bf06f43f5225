#pragma once
// A particle of the paper's world model (section III): position and speed, plus the journal
// version's age. Packed in 24 bytes; the tracker keeps them sorted by cell.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pgt::grid {

struct Particle {
  float x_m = 0, z_m = 0;      // position in the ego frame (continuous, not snapped to cells)
  float vx_mps = 0, vz_mps = 0;  // ground velocity in ego axes
  std::uint32_t age = 0;       // cycles survived since initialisation
  std::int32_t cell = -1;      // linear cell index after prediction; -1 outside the grid
};
static_assert(sizeof(Particle) == 24, "Particle is meant to stay packed");

// Read-only view of a contiguous particle population.
class ParticleView {
 public:
  ParticleView(const Particle* data, std::size_t size) : data_(data), size_(size) {}
  const Particle* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const Particle* begin() const { return data_; }
  const Particle* end() const { return data_ + size_; }
  const Particle& operator[](std::size_t i) const { return data_[i]; }
  std::vector<Particle> to_vector() const { return {begin(), end()}; }

 private:
  const Particle* data_;
  std::size_t size_;
};

}  // namespace pgt::grid
