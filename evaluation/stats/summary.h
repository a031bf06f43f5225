#pragma once
// Statistics of a metric over seeds: what the suite's summary.json gives per metric (the 95 %
// interval from the Student-t distribution in welch.h).
#include <vector>

namespace pgt::eval {

struct SampleSummary {
  int n = 0;
  double mean = 0, std = 0;      // std: sample standard deviation (n - 1); 0 when n < 2
  double median = 0, min = 0, max = 0;
  double ci95_low = 0, ci95_high = 0;  // 95 % interval of the mean (Student t, n - 1 dof); the mean when n < 2
};

// Summary of the finite values (NaN and infinities are left out); n = 0 when none is finite.
SampleSummary summarize(const std::vector<double>& values);

}  // namespace pgt::eval
