// Welch's t and the Student-t distribution against closed forms and independently computed values
// (mpmath 1.3 at 30 digits: betainc for the cdf, findroot for quantiles).
#include "evaluation/stats/welch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace pgt::eval {
namespace {

TEST(IncompleteBeta, ClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(regularized_incomplete_beta(2.5, 1, x), std::pow(x, 2.5), 1e-14) << x;   // I_x(a, 1) = x^a
    EXPECT_NEAR(regularized_incomplete_beta(1, 3.5, x), 1 - std::pow(1 - x, 3.5), 1e-14) << x;
  }
  EXPECT_NEAR(regularized_incomplete_beta(7.3, 7.3, 0.5), 0.5, 1e-14);  // symmetric
  EXPECT_THROW(regularized_incomplete_beta(0, 1, 0.5), std::invalid_argument);
  EXPECT_THROW(regularized_incomplete_beta(1, 1, 1.5), std::invalid_argument);
}

TEST(StudentT, CdfClosedForms) {
  for (double t : {-30.0, -2.0, -0.5, 0.0, 0.3, 1.0, 4.0, 100.0}) {
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / M_PI, 1e-14) << t;            // Cauchy
    EXPECT_NEAR(student_t_cdf(t, 2), 0.5 + t / (2 * std::sqrt(2 + t * t)), 1e-14) << t;  // df = 2
  }
  EXPECT_DOUBLE_EQ(student_t_cdf(1, 1), 0.75);
  EXPECT_EQ(student_t_cdf(std::numeric_limits<double>::infinity(), 3), 1.0);
  // Non-integer degrees of freedom (mpmath).
  EXPECT_NEAR(student_t_cdf(-2.5, 3.7), 0.0359110114559134, 1e-13);
  EXPECT_NEAR(student_t_cdf(0.3, 1.5), 0.599763901598208, 1e-13);
}

TEST(StudentT, QuantilesMatchTables) {
  struct Case {
    double p, df, t;
  };
  for (const Case& c : {Case{0.975, 1, 12.7062047361747}, Case{0.975, 2, 4.30265272974946},
                        Case{0.975, 3, 3.18244630528371}, Case{0.975, 5, 2.57058183563632},
                        Case{0.975, 7.5, 2.33303962686497}, Case{0.975, 10, 2.22813885198627},
                        Case{0.975, 30, 2.04227245630124}, Case{0.975, 1000, 1.96233908082641},
                        Case{0.975, 1e6, 1.95996635681411}, Case{0.995, 4, 4.60409487134999},
                        Case{0.9, 2.5, 1.73025092880718}}) {
    EXPECT_NEAR(student_t_quantile(c.p, c.df), c.t, 1e-10 * c.t) << "p " << c.p << " df " << c.df;
    EXPECT_NEAR(student_t_quantile(1 - c.p, c.df), -c.t, 1e-10 * c.t) << "p " << 1 - c.p << " df " << c.df;
  }
  EXPECT_EQ(student_t_quantile(0.5, 4), 0.0);
  for (double p : {0.01, 0.3, 0.8, 0.999}) EXPECT_NEAR(student_t_cdf(student_t_quantile(p, 6.2), 6.2), p, 1e-14);
  EXPECT_THROW(student_t_quantile(1, 3), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(0.5, 0), std::invalid_argument);
}

TEST(SampleStats, ConstantSamplesAreExact) {
  const SampleStats s = sample_stats({0.1, 0.1, 0.1});
  EXPECT_EQ(s.mean, 0.1);  // not 0.30000000000000004 / 3
  EXPECT_EQ(s.variance, 0.0);
  const SampleStats v = sample_stats({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(v.mean, 2.5);
  EXPECT_DOUBLE_EQ(v.variance, 5.0 / 3.0);
  EXPECT_EQ(sample_stats({7}).n, 1);
  EXPECT_EQ(sample_stats({7}).variance, 0.0);
}

// Wikipedia, "Welch's t-test", example 2 (t = 2.46, df = 25.0, p = 0.021); exact values from mpmath.
TEST(Welch, TextbookExample) {
  const std::vector<double> a1 = {27.5, 21.0, 19.0, 23.6, 17.0, 17.9, 16.9, 20.1, 21.9, 22.6, 23.1, 19.6, 19.0, 21.7, 21.4};
  const std::vector<double> a2 = {27.1, 22.0, 20.8, 23.4, 23.4, 23.5, 25.8, 22.0, 24.8, 20.2, 21.9, 22.1, 22.9, 20.5, 24.4};
  const auto r = welch_test(a1, a2);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->difference, 2.16666666666667, 1e-12);
  EXPECT_NEAR(r->t, 2.455356398286, 1e-10);
  ASSERT_TRUE(r->df);
  EXPECT_NEAR(*r->df, 24.9885292902314, 1e-10);
  EXPECT_NEAR(r->p, 0.0213780014628671, 1e-12);
  EXPECT_NEAR(r->ci_low, 0.349237066192405, 1e-10);
  EXPECT_NEAR(r->ci_high, 3.98409626714093, 1e-10);
  EXPECT_TRUE(r->significant);
  // Swapping the samples flips the difference and the interval, nothing else.
  const auto s = welch_test(a2, a1);
  EXPECT_NEAR(s->difference, -r->difference, 1e-12);
  EXPECT_NEAR(s->ci_low, -r->ci_high, 1e-10);
  EXPECT_NEAR(s->p, r->p, 1e-15);
}

TEST(Welch, SmallUnequalSamples) {
  // n = 3 against n = 4, and n = 2 against n = 3 with very different spreads (mpmath).
  const auto r = welch_test({1.63, 1.58, 1.65}, {1.71, 1.75, 1.69, 1.80});
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->difference, 0.1175, 1e-12);
  EXPECT_NEAR(r->t, 3.67381885919588, 1e-9);
  EXPECT_NEAR(*r->df, 4.98839879987585, 1e-9);
  EXPECT_NEAR(r->p, 0.0144453652653086, 1e-11);
  EXPECT_NEAR(r->ci_low, 0.0352273625989325, 1e-10);
  EXPECT_NEAR(r->ci_high, 0.199772637401068, 1e-10);
  const auto w = welch_test({10, 12}, {11, 30, 14});
  ASSERT_TRUE(w);
  EXPECT_NEAR(*w->df, 2.11317524533532, 1e-9);
  EXPECT_NEAR(w->p, 0.339236051119261, 1e-11);
  EXPECT_NEAR(w->ci_low, -17.1260159384817, 1e-8);
  EXPECT_NEAR(w->ci_high, 31.7926826051484, 1e-8);
  EXPECT_FALSE(w->significant);
}

TEST(Welch, EdgeCases) {
  EXPECT_FALSE(welch_test({1}, {1, 2}));  // n < 2: no test
  EXPECT_FALSE(welch_test({1, 2}, {}));
  // Both constant and equal: no difference at all.
  const auto same = welch_test({5, 5, 5}, {5, 5});
  ASSERT_TRUE(same);
  EXPECT_EQ(same->difference, 0.0);
  EXPECT_EQ(same->ci_low, 0.0);
  EXPECT_EQ(same->ci_high, 0.0);
  EXPECT_EQ(same->p, 1.0);
  EXPECT_FALSE(same->significant);
  EXPECT_FALSE(same->df);
  // Both constant but different (a frame count of 6 against 110 on every seed): a certain change.
  const auto moved = welch_test({6, 6, 6}, {110, 110, 110});
  ASSERT_TRUE(moved);
  EXPECT_EQ(moved->difference, 104.0);
  EXPECT_EQ(moved->ci_low, 104.0);
  EXPECT_EQ(moved->ci_high, 104.0);
  EXPECT_EQ(moved->p, 0.0);
  EXPECT_TRUE(moved->significant);
  EXPECT_TRUE(std::isinf(moved->t));
  // One side constant: Welch-Satterthwaite gives the other side's n - 1.
  const auto one = welch_test({4, 4, 4, 4}, {1, 2, 3});
  ASSERT_TRUE(one);
  EXPECT_NEAR(*one->df, 2.0, 1e-12);
  EXPECT_NEAR(one->t, -2.0 / std::sqrt(1.0 / 3.0), 1e-12);
  // The same samples: t = 0, p = 1.
  const auto self = welch_test({1.5, 2.5, 2.0}, {1.5, 2.5, 2.0});
  EXPECT_EQ(self->difference, 0.0);
  EXPECT_NEAR(self->p, 1.0, 1e-15);
  EXPECT_FALSE(self->significant);
}

// Exact p values counted by hand over every split (C(10, 5) = 252 for five against five).
TEST(MannWhitney, ExactSmallSamples) {
  const auto separated = mann_whitney_test({1, 2, 3, 4, 5}, {6, 7, 8, 9, 10});
  ASSERT_TRUE(separated);
  EXPECT_DOUBLE_EQ(separated->u, 25);
  EXPECT_NEAR(separated->p, 2.0 / 252, 1e-15);  // only the two most extreme splits
  EXPECT_TRUE(separated->exact);
  EXPECT_TRUE(separated->significant);
  // follow_leader's lag at N_C = 50 and at N_C = 5 (seeds 1-5): Welch's t gives p = 0.061 because
  // two seeds still converge fast; the ranks see the change (10 of 252 splits as extreme).
  const auto lag = mann_whitney_test({6, 3, 3, 4, 7}, {110, 102, 107, 4, 12});
  EXPECT_DOUBLE_EQ(lag->u, 22.5);  // the 4 against 4 tie counts a half
  EXPECT_NEAR(lag->p, 10.0 / 252, 1e-15);
  EXPECT_TRUE(lag->significant);
  const auto ties = mann_whitney_test({1, 2, 2, 3}, {2, 3, 3, 4});
  EXPECT_DOUBLE_EQ(ties->u, 13);
  EXPECT_NEAR(ties->p, 20.0 / 70, 1e-15);
  EXPECT_FALSE(ties->significant);
  // Three against three: no split is rarer than 2 in 20, so nothing is ever significant at 5 %.
  EXPECT_NEAR(mann_whitney_test({1, 2, 3}, {4, 5, 6})->p, 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(mann_whitney_test({2, 2, 2}, {2, 2, 2})->p, 1.0);
  EXPECT_FALSE(mann_whitney_test({1}, {2, 3}).has_value());
}

// Beyond 200 000 splits: the normal approximation with continuity correction (no ties here).
TEST(MannWhitney, NormalApproximationForLargeSamples) {
  std::vector<double> a, b;
  for (int x = 0; x < 30; ++x) a.push_back(x), b.push_back(x + 5.5);
  const auto r = mann_whitney_test(a, b);
  EXPECT_FALSE(r->exact);
  EXPECT_DOUBLE_EQ(r->u, 600);
  // z = (|R_b - 915| - 0.5) / sqrt(30 * 30 / 12 * 61), p = erfc(z / sqrt 2), computed independently.
  EXPECT_NEAR(r->p, 0.02708631838829596, 1e-12);
}

}  // namespace
}  // namespace pgt::eval
