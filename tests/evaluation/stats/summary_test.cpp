#include "evaluation/stats/summary.h"

#include "evaluation/stats/welch.h"

#include <cmath>

#include <gtest/gtest.h>

namespace pgt::eval {
namespace {

// Two-sided 95 % points of Student's t from the standard tables.
TEST(Statistics, StudentTQuantilesMatchTheTables) {
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.3027, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 9), 2.2622, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 29), 2.0452, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.975, 1e6), 1.95996, 1e-4);  // the normal's
  EXPECT_NEAR(student_t_quantile(0.995, 4), 4.6041, 1e-4);
  EXPECT_NEAR(student_t_quantile(0.025, 4), -2.7764, 1e-4);
}

TEST(Statistics, StudentTCdfIsSymmetricAndExactAtOneDof) {
  // One degree of freedom is the Cauchy distribution: F(t) = 1/2 + atan(t)/pi.
  for (const double t : {-3.0, -0.5, 0.0, 0.7, 2.0, 40.0})
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / M_PI, 1e-12) << t;
  EXPECT_NEAR(student_t_cdf(1.3, 7.5) + student_t_cdf(-1.3, 7.5), 1.0, 1e-12);
}

TEST(Statistics, SummaryOfASample) {
  const SampleSummary s = summarize({2, 4, 4, 4, 5, 5, 7, 9});
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5);
  EXPECT_NEAR(s.std, std::sqrt(32.0 / 7), 1e-12);
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_DOUBLE_EQ(s.min, 2);
  EXPECT_DOUBLE_EQ(s.max, 9);
  const double half = 2.364624 * std::sqrt(32.0 / 7) / std::sqrt(8.0);  // t(0.975, 7)
  EXPECT_NEAR(s.ci95_low, 5 - half, 1e-5);
  EXPECT_NEAR(s.ci95_high, 5 + half, 1e-5);
}

TEST(Statistics, NonFiniteValuesAreLeftOutAndOneValueHasNoSpread) {
  const SampleSummary s = summarize({NAN, 3.0, INFINITY});
  EXPECT_EQ(s.n, 1);
  EXPECT_DOUBLE_EQ(s.mean, 3);
  EXPECT_DOUBLE_EQ(s.std, 0);
  EXPECT_DOUBLE_EQ(s.ci95_low, 3);
  EXPECT_DOUBLE_EQ(s.ci95_high, 3);
  EXPECT_EQ(summarize({}).n, 0);
  EXPECT_TRUE(std::isnan(summarize({NAN}).mean));
}

}  // namespace
}  // namespace pgt::eval
