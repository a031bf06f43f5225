#include "tracker/reconstruction/orientation_histogram.h"

#include <algorithm>
#include <cmath>

namespace pgt::recon {
namespace {

float wrap_360(float deg) {
  float w = std::fmod(deg, 360.0f);
  if (w < 0.0f) w += 360.0f;
  return w >= 360.0f ? 0.0f : w;
}

// Finds the hill around the highest bin of h, returns it and zeroes its bins in h and s.
HistogramPeak extract_peak(std::vector<float>& h, std::vector<float>& s, float bin_deg) {
  const int n = static_cast<int>(h.size());
  const auto at = [n](int i) { return static_cast<std::size_t>(((i % n) + n) % n); };
  const int top = static_cast<int>(std::max_element(h.begin(), h.end()) - h.begin());
  int left = 0;   // bins taken to the left of top
  while (left + 1 < n && h[at(top - left - 1)] > 0.0f && h[at(top - left - 1)] <= h[at(top - left)]) ++left;
  int right = 0;
  while (left + right + 1 < n && h[at(top + right + 1)] > 0.0f &&
         h[at(top + right + 1)] <= h[at(top + right)])
    ++right;

  HistogramPeak peak;
  float moment = 0.0f;  // sum of i * h[i], with i unwrapped relative to top (eq. 20)
  float speed = 0.0f;
  for (int k = -left; k <= right; ++k) {
    const std::size_t i = at(top + k);
    peak.weight += h[i];
    moment += static_cast<float>(k) * h[i];
    speed += s[i];
    h[i] = 0.0f;
    s[i] = 0.0f;
  }
  const float centre_bins = static_cast<float>(top) + moment / peak.weight;
  peak.orientation_deg = wrap_360(centre_bins * bin_deg);
  peak.mean_speed_mps = speed / peak.weight;  // eq. 21: vote-weighted mean magnitude
  peak.first_bin = static_cast<int>(at(top - left));
  peak.bin_count = left + right + 1;
  return peak;
}

}  // namespace

OrientationHistogram::OrientationHistogram(float bin_deg)
    : bin_deg_(bin_deg),
      inv_bin_deg_(1.0f / bin_deg),
      votes_(static_cast<std::size_t>(std::lround(360.0f / bin_deg)), 0.0f),
      speed_sum_(votes_.size(), 0.0f) {}

void OrientationHistogram::add(float orientation_deg, float speed_mps, float weight) {
  const int n = bin_count();
  // Orientations from augment_points are already in [0, 360): skip the fmod then.
  const float deg = orientation_deg >= 0.0f && orientation_deg < 360.0f ? orientation_deg : wrap_360(orientation_deg);
  const float t = deg * inv_bin_deg_;  // position in bins, centres at integers
  const int i0 = std::min(static_cast<int>(t), n - 1);
  const float w1 = t - static_cast<float>(i0);
  const auto b0 = static_cast<std::size_t>(i0 % n);
  const auto b1 = static_cast<std::size_t>((i0 + 1) % n);
  votes_[b0] += weight * (1.0f - w1);
  votes_[b1] += weight * w1;
  speed_sum_[b0] += weight * (1.0f - w1) * speed_mps;
  speed_sum_[b1] += weight * w1 * speed_mps;
  total_ += weight;
}

void OrientationHistogram::clear() {
  std::fill(votes_.begin(), votes_.end(), 0.0f);
  std::fill(speed_sum_.begin(), speed_sum_.end(), 0.0f);
  total_ = 0.0f;
}

std::vector<HistogramPeak> OrientationHistogram::peaks() const {
  std::vector<float> h = votes_;
  std::vector<float> s = speed_sum_;
  std::vector<HistogramPeak> out;
  // Tiny remainders from float round-off are not peaks.
  const float floor = 1e-6f * std::max(total_, 1.0f);
  while (*std::max_element(h.begin(), h.end()) > floor) out.push_back(extract_peak(h, s, bin_deg_));
  std::stable_sort(out.begin(), out.end(),
                   [](const HistogramPeak& a, const HistogramPeak& b) { return a.weight > b.weight; });
  return out;
}

HistogramPeak OrientationHistogram::largest_peak() const {
  if (total_ <= 0.0f) return {};
  std::vector<float> h = votes_;
  std::vector<float> s = speed_sum_;
  // Extraction order is by height of the top bin; the heaviest peak can come later.
  HistogramPeak best;
  const float floor = 1e-6f * std::max(total_, 1.0f);
  while (*std::max_element(h.begin(), h.end()) > floor) {
    const HistogramPeak p = extract_peak(h, s, bin_deg_);
    if (p.weight > best.weight) best = p;
  }
  return best;
}

float angle_difference_deg(float a_deg, float b_deg) {
  const float d = wrap_360(a_deg - b_deg);
  return d > 180.0f ? 360.0f - d : d;
}

}  // namespace pgt::recon
