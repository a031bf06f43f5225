#include "evaluation/stats/summary.h"

#include "evaluation/stats/welch.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pgt::eval {
SampleSummary summarize(const std::vector<double>& values) {
  std::vector<double> v;
  for (const double x : values)
    if (std::isfinite(x)) v.push_back(x);
  SampleSummary s;
  s.n = static_cast<int>(v.size());
  if (v.empty()) {
    s.mean = s.std = s.median = s.min = s.max = s.ci95_low = s.ci95_high = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  std::sort(v.begin(), v.end());
  s.min = v.front();
  s.max = v.back();
  const std::size_t h = v.size() / 2;
  s.median = v.size() % 2 ? v[h] : 0.5 * (v[h - 1] + v[h]);
  double sum = 0;
  for (const double x : v) sum += x;
  s.mean = sum / s.n;
  s.ci95_low = s.ci95_high = s.mean;
  if (s.n >= 2) {
    double sq = 0;
    for (const double x : v) sq += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(sq / (s.n - 1));
    const double half = student_t_quantile(0.975, s.n - 1) * s.std / std::sqrt(static_cast<double>(s.n));
    s.ci95_low = s.mean - half;
    s.ci95_high = s.mean + half;
  }
  return s;
}

}  // namespace pgt::eval
