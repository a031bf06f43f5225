#pragma once
// Statistics of a metric over seeds: what the suite's summary.json gives per metric, and the
// Student-t distribution its 95 % intervals (and pgt compare's tests) rest on.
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

// P(T <= t) for Student's t with `dof` > 0 degrees of freedom (dof may be fractional, as
// Welch-Satterthwaite's are), through the regularized incomplete beta function.
double student_t_cdf(double t, double dof);

// The t with student_t_cdf(t, dof) = p, for 0 < p < 1 (bisection on the CDF to 1e-10).
double student_t_quantile(double p, double dof);

}  // namespace pgt::eval
