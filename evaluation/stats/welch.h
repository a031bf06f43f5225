#pragma once
// Welch's two-sample t-test (unequal variances, Welch-Satterthwaite degrees of freedom) and the
// Student-t distribution it needs. Pure functions of plain numbers; no I/O.
//
//   d  = mean(b) - mean(a)
//   se = sqrt(s_a^2 / n_a + s_b^2 / n_b)                       (s^2: sample variance, n - 1)
//   df = se^4 / ((s_a^2/n_a)^2 / (n_a - 1) + (s_b^2/n_b)^2 / (n_b - 1))
//   t  = d / se,  p = 2 (1 - T_df(|t|)),  interval d -+ T_df^-1(1 - alpha/2) se
#include <optional>
#include <vector>

namespace pgt::eval {

// P(T <= t) for Student's t with df > 0 degrees of freedom (df need not be an integer), from the
// regularized incomplete beta function: for t >= 0, 1 - I_x(df/2, 1/2) / 2 with x = df / (df + t^2).
double student_t_cdf(double t, double df);

// The t with student_t_cdf(t, df) = p, for 0 < p < 1 (bisection to double precision).
double student_t_quantile(double p, double df);

// I_x(a, b), the regularized incomplete beta function, for a, b > 0 and 0 <= x <= 1 (continued
// fraction, modified Lentz; Numerical Recipes 3rd ed. §6.4).
double regularized_incomplete_beta(double a, double b, double x);

struct SampleStats {
  int n = 0;
  double mean = 0;      // exactly the value when every value is the same
  double variance = 0;  // sample variance (divisor n - 1); 0 when n < 2 or every value is the same
  double min = 0, max = 0;
};
SampleStats sample_stats(const std::vector<double>& values);

struct WelchResult {
  double difference = 0;            // mean(b) - mean(a)
  double ci_low = 0, ci_high = 0;   // the (1 - alpha) interval of the difference
  double standard_error = 0;
  double t = 0;                     // +-inf when the standard error is 0 and the difference is not
  std::optional<double> df;         // absent when the standard error is 0
  double p = 1;                     // two-sided
  bool significant = false;         // p < alpha
};

// Welch's test of b against a. nullopt when either sample has fewer than two values. Zero standard
// error (both samples constant): difference 0 -> p = 1, interval [0, 0], not significant; any other
// difference -> p = 0, interval [d, d], significant (a constant sample has no noise to hide in).
std::optional<WelchResult> welch_test(const std::vector<double>& a, const std::vector<double>& b,
                                      double alpha = 0.05);

// The Mann-Whitney U (Wilcoxon rank-sum) test of b against a: no assumption on the shape of the
// distributions, so a lag that jumps from 5 to 110 frames on three seeds of five is still a change.
// Ties get mid-ranks. p is two-sided and exact (every split of the pooled values into two groups of
// the sizes, counted) while there are at most 200 000 splits, else the normal approximation with
// the tie correction. nullopt when either sample has fewer than two values.
struct RankTestResult {
  double u = 0;        // U of b: pairs (a_i, b_j) with b_j > a_i, ties counting a half
  double p = 1;        // two-sided
  bool exact = true;
  bool significant = false;  // p < alpha
};
std::optional<RankTestResult> mann_whitney_test(const std::vector<double>& a, const std::vector<double>& b,
                                                double alpha = 0.05);

}  // namespace pgt::eval
