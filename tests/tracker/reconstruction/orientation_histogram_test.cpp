#include "tracker/reconstruction/orientation_histogram.h"

#include <gtest/gtest.h>

namespace pgt::recon {
namespace {

TEST(OrientationHistogram, WrapAroundAtZeroIsOnePeak) {
  OrientationHistogram h(5.0f);
  h.add(358.0f, 2.0f);
  h.add(2.0f, 4.0f);
  const auto peaks = h.peaks();
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_FLOAT_EQ(peaks[0].weight, 2.0f);
  EXPECT_LT(angle_difference_deg(peaks[0].orientation_deg, 0.0f), 1e-3f);
  EXPECT_NEAR(peaks[0].mean_speed_mps, 3.0f, 1e-5f);  // eq. 21: mean magnitude of the peak
}

TEST(OrientationHistogram, CentreOfWeightIsNotQuantisedToBins) {
  // eq. 20 with linearly split votes: the centre of weight is the mean orientation.
  OrientationHistogram h(5.0f);
  for (const float a : {131.0f, 134.0f, 135.0f, 137.0f}) h.add(a, 1.0f);
  const HistogramPeak p = h.largest_peak();
  EXPECT_NEAR(p.orientation_deg, 134.25f, 1e-3f);
  EXPECT_FLOAT_EQ(p.weight, 4.0f);
}

TEST(OrientationHistogram, SeparatesOpposedPeaksHeaviestFirst) {
  OrientationHistogram h(5.0f);
  for (int i = 0; i < 4; ++i) h.add(270.0f, 1.0f);
  for (int i = 0; i < 10; ++i) h.add(90.0f + static_cast<float>(i % 3), 5.0f);
  const auto peaks = h.peaks();
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_FLOAT_EQ(peaks[0].weight, 10.0f);
  EXPECT_NEAR(peaks[0].orientation_deg, 90.9f, 1e-3f);
  EXPECT_NEAR(peaks[0].mean_speed_mps, 5.0f, 1e-5f);
  EXPECT_FLOAT_EQ(peaks[1].weight, 4.0f);
  EXPECT_NEAR(peaks[1].orientation_deg, 270.0f, 1e-3f);
  EXPECT_NEAR(h.largest_peak().orientation_deg, peaks[0].orientation_deg, 1e-5f);
}

TEST(OrientationHistogram, LargestPeakIsTheHeaviestNotTheHighestBin) {
  // A narrow tall spike at 0° against a wide, heavier hill around 180°.
  OrientationHistogram h(5.0f);
  for (int i = 0; i < 6; ++i) h.add(0.0f, 1.0f);
  for (const float a : {170.0f, 175.0f, 180.0f, 185.0f, 190.0f}) {
    h.add(a, 1.0f);
    h.add(a, 1.0f);
  }
  h.add(180.0f, 1.0f);  // the hill's top, still lower than the spike
  const HistogramPeak p = h.largest_peak();
  EXPECT_FLOAT_EQ(p.weight, 11.0f);
  EXPECT_NEAR(p.orientation_deg, 180.0f, 1e-3f);
}

TEST(OrientationHistogram, EmptyHasNoPeaks) {
  const OrientationHistogram h(5.0f);
  EXPECT_TRUE(h.peaks().empty());
  EXPECT_FLOAT_EQ(h.largest_peak().weight, 0.0f);
  EXPECT_EQ(h.bin_count(), 72);
}

TEST(AngleDifference, IsTheShortWayRound) {
  EXPECT_FLOAT_EQ(angle_difference_deg(350.0f, 10.0f), 20.0f);
  EXPECT_FLOAT_EQ(angle_difference_deg(10.0f, 350.0f), 20.0f);
  EXPECT_FLOAT_EQ(angle_difference_deg(0.0f, 180.0f), 180.0f);
  EXPECT_FLOAT_EQ(angle_difference_deg(-90.0f, 270.0f), 0.0f);
}

}  // namespace
}  // namespace pgt::recon
