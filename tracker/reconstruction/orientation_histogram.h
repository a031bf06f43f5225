#pragma once
// The circular (polar) histogram of motion orientations used per polar-grid cell (Fig. 6c)
// and per obstacle (Fig. 9c), and its peaks (eq. 20) with their magnitude (eq. 21).
#include <vector>

namespace pgt::recon {

struct HistogramPeak {
  float weight = 0.0f;         // eq. 20: sum of h[i] over the peak's bins (votes)
  float orientation_deg = 0;   // eq. 20: centre of weight, as an angle in [0, 360)
  float mean_speed_mps = 0;    // eq. 21: mean |d| of the vectors in the peak
  int first_bin = 0;           // the peak spans bins first_bin .. first_bin + bin_count - 1 (mod)
  int bin_count = 0;
};

// Bin i is centred on i * bin_deg. Each vote is split linearly between the two nearest bin
// centres, so eq. 20's centre of weight recovers orientations between centres instead of
// rounding them to the 5° grid; the wrap-around at 0°/360° is handled by the modulo.
class OrientationHistogram {
 public:
  explicit OrientationHistogram(float bin_deg = 5.0f);

  void add(float orientation_deg, float speed_mps, float weight = 1.0f);
  void clear();
  int bin_count() const { return static_cast<int>(votes_.size()); }
  float bin_deg() const { return bin_deg_; }
  float votes(int bin) const { return votes_[static_cast<std::size_t>(bin)]; }
  float total_weight() const { return total_; }

  // Peaks, heaviest first. A peak is a hill: from the highest remaining bin it extends on
  // both sides while the bins are non-empty and do not rise again; its bins are then
  // removed and the next peak is searched, until no votes are left.
  std::vector<HistogramPeak> peaks() const;
  // The largest peak (P_max of eq. 21), or a zero-weight peak when empty.
  HistogramPeak largest_peak() const;

 private:
  float bin_deg_;
  float inv_bin_deg_;
  std::vector<float> votes_;      // h[i]
  std::vector<float> speed_sum_;  // sum of weight * |d| per bin, for eq. 21
  float total_ = 0.0f;
};

// Smallest absolute difference of two orientations, degrees in [0, 180].
float angle_difference_deg(float a_deg, float b_deg);

}  // namespace pgt::recon
