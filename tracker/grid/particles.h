#pragma once
// A particle of the paper's world model (section III): position and speed, in 16 bytes (one SIMD
// register). The journal version's age is kept beside it by the tracker (ParticleGrid::age), and
// its cell follows from its position; the tracker keeps them sorted by cell.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pgt::grid {

struct alignas(16) Particle {
  float x_m = 0, z_m = 0;      // position in the ego frame (continuous, not snapped to cells)
  float vx_mps = 0, vz_mps = 0;  // ground velocity in ego axes
};
static_assert(sizeof(Particle) == 16, "Particle is meant to stay packed");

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
