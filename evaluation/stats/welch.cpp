#include "evaluation/stats/welch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pgt::eval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The continued fraction of I_x(a, b) (Numerical Recipes 3rd ed. eq. 6.4.5), by modified Lentz.
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300, kEps = 1e-16;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1 / d;
  double h = d;
  // Convergence takes O(sqrt(max(a, b))) terms: ample for df up to ~1e9.
  for (int m = 1; m <= 100000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1) < kEps) return h;
  }
  return h;  // not converged to 1e-16; the last value is still accurate to far better than we print
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0) || !(b > 0) || !(x >= 0) || !(x <= 1))
    throw std::invalid_argument("regularized_incomplete_beta: needs a, b > 0 and 0 <= x <= 1");
  if (x == 0 || x == 1) return x;
  // x^a (1-x)^b / (a B(a, b)), in logs.
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
                                b * std::log1p(-x));
  // The fraction converges fast for x < (a + 1) / (a + b + 2); use I_x(a, b) = 1 - I_{1-x}(b, a) beyond.
  if (x < (a + 1) / (a + b + 2)) return front * beta_continued_fraction(a, b, x) / a;
  return 1 - front * beta_continued_fraction(b, a, 1 - x) / b;
}

double student_t_cdf(double t, double df) {
  if (!(df > 0)) throw std::invalid_argument("student_t_cdf: needs df > 0");
  if (std::isnan(t)) return t;
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double x = df / (df + t * t);
  const double tail = 0.5 * regularized_incomplete_beta(0.5 * df, 0.5, x);  // P(T > |t|)
  return t >= 0 ? 1 - tail : tail;
}

double student_t_quantile(double p, double df) {
  if (!(p > 0) || !(p < 1)) throw std::invalid_argument("student_t_quantile: needs 0 < p < 1");
  if (!(df > 0)) throw std::invalid_argument("student_t_quantile: needs df > 0");
  if (p < 0.5) return -student_t_quantile(1 - p, df);
  if (p == 0.5) return 0;
  double lo = 0, hi = 1;
  while (student_t_cdf(hi, df) < p) {
    lo = hi;
    hi *= 2;
    if (hi > 1e300) return kInf;
  }
  // The cdf is increasing: halve [lo, hi] until the two ends are adjacent doubles.
  for (int i = 0; i < 2000 && hi - lo > 0; ++i) {
    const double mid = lo + 0.5 * (hi - lo);
    if (mid <= lo || mid >= hi) break;
    (student_t_cdf(mid, df) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SampleStats sample_stats(const std::vector<double>& values) {
  SampleStats s;
  s.n = static_cast<int>(values.size());
  if (values.empty()) return s;
  const auto [min, max] = std::minmax_element(values.begin(), values.end());
  s.min = *min;
  s.max = *max;
  if (s.min == s.max) {  // constant: exact mean, no rounding noise in the variance
    s.mean = s.min;
    return s;
  }
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n < 2) return s;
  double ss = 0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.variance = ss / (s.n - 1);
  return s;
}

std::optional<WelchResult> welch_test(const std::vector<double>& a, const std::vector<double>& b, double alpha) {
  const SampleStats sa = sample_stats(a), sb = sample_stats(b);
  if (sa.n < 2 || sb.n < 2) return std::nullopt;
  WelchResult r;
  r.difference = sb.mean - sa.mean;
  const double va = sa.variance / sa.n, vb = sb.variance / sb.n;
  r.standard_error = std::sqrt(va + vb);
  if (r.standard_error == 0) {
    r.ci_low = r.ci_high = r.difference;
    r.t = r.difference == 0 ? 0.0 : std::copysign(kInf, r.difference);
    r.p = r.difference == 0 ? 1.0 : 0.0;
    r.significant = r.difference != 0;
    return r;
  }
  // Welch-Satterthwaite; a constant side contributes nothing (df = n - 1 of the other side).
  const double df = (va + vb) * (va + vb) / (va * va / (sa.n - 1) + vb * vb / (sb.n - 1));
  r.df = df;
  r.t = r.difference / r.standard_error;
  // Two-sided p = 2 P(T > |t|) = I_x(df/2, 1/2), x = df / (df + t^2): no 1 - cdf cancellation.
  r.p = std::min(1.0, regularized_incomplete_beta(0.5 * df, 0.5, df / (df + r.t * r.t)));
  const double q = student_t_quantile(1 - alpha / 2, df);
  r.ci_low = r.difference - q * r.standard_error;
  r.ci_high = r.difference + q * r.standard_error;
  r.significant = r.p < alpha;
  return r;
}

std::optional<RankTestResult> mann_whitney_test(const std::vector<double>& a, const std::vector<double>& b,
                                                double alpha) {
  if (a.size() < 2 || b.size() < 2) return std::nullopt;
  const std::size_t na = a.size(), nb = b.size(), n = na + nb;
  // Mid-ranks of the pooled sample (1-based).
  std::vector<std::pair<double, std::size_t>> pooled;
  for (std::size_t i = 0; i < na; ++i) pooled.emplace_back(a[i], i);
  for (std::size_t j = 0; j < nb; ++j) pooled.emplace_back(b[j], na + j);
  std::sort(pooled.begin(), pooled.end());
  std::vector<double> rank(n);
  double tie_term = 0;  // sum of t^3 - t over groups of ties
  for (std::size_t i = 0; i < n;) {
    std::size_t k = i;
    while (k + 1 < n && pooled[k + 1].first == pooled[i].first) ++k;
    const double mid = 0.5 * static_cast<double>(i + k) + 1;
    for (std::size_t m = i; m <= k; ++m) rank[pooled[m].second] = mid;
    const double t = static_cast<double>(k - i + 1);
    tie_term += t * t * t - t;
    i = k + 1;
  }
  double rank_sum_b = 0;
  for (std::size_t j = 0; j < nb; ++j) rank_sum_b += rank[na + j];
  RankTestResult r;
  r.u = rank_sum_b - static_cast<double>(nb * (nb + 1)) / 2;
  const double mean_sum = static_cast<double>(nb) * static_cast<double>(n + 1) / 2;
  const double observed = std::abs(rank_sum_b - mean_sum);

  // Exact: every way to choose which nb of the n pooled ranks are b's.
  double splits = 1;
  for (std::size_t k = 1; k <= nb; ++k) splits = splits * static_cast<double>(n - nb + k) / static_cast<double>(k);
  if (splits <= 200000) {
    std::vector<std::size_t> pick(nb);
    for (std::size_t k = 0; k < nb; ++k) pick[k] = k;
    std::vector<double> ranks(rank);
    std::sort(ranks.begin(), ranks.end());
    long long extreme = 0, total = 0;
    while (true) {
      double sum = 0;
      for (const std::size_t k : pick) sum += ranks[k];
      ++total;
      if (std::abs(sum - mean_sum) >= observed - 1e-9) ++extreme;
      // Next combination in lexicographic order.
      std::size_t k = nb;
      while (k > 0 && pick[k - 1] == n - nb + k - 1) --k;
      if (k == 0) break;
      ++pick[k - 1];
      for (std::size_t m = k; m < nb; ++m) pick[m] = pick[m - 1] + 1;
    }
    r.p = static_cast<double>(extreme) / static_cast<double>(total);
  } else {
    r.exact = false;
    const double dn = static_cast<double>(n);
    const double variance =
        static_cast<double>(na * nb) / 12.0 * ((dn + 1) - tie_term / (dn * (dn - 1)));
    if (variance <= 0) {
      r.p = 1;
    } else {
      const double z = std::max(0.0, observed - 0.5) / std::sqrt(variance);  // continuity correction
      r.p = std::min(1.0, std::erfc(z / std::sqrt(2.0)));
    }
  }
  r.significant = r.p < alpha;
  return r;
}

}  // namespace pgt::eval
