// AgeHistogram: ages in whole milliseconds, merged across processes, with
// the percentile the real-time summary reports (state_age_ms_p95, ...).
#include "flocktrack/common/age_histogram.hpp"

#include <gtest/gtest.h>

namespace {

using flocktrack::AgeHistogram;

TEST(AgeHistogram, EmptyHasNoPercentile) {
  EXPECT_FALSE(AgeHistogram().percentile(0.95).has_value());
}

TEST(AgeHistogram, PercentileIsTheSmallestAgeCoveringTheFraction) {
  AgeHistogram h;
  for (int ms = 1; ms <= 100; ++ms) h.add(ms);
  EXPECT_EQ(h.total(), 100u);
  EXPECT_EQ(*h.percentile(0.95), 95.0);
  EXPECT_EQ(*h.percentile(0.5), 50.0);
  EXPECT_EQ(*h.percentile(1.0), 100.0);
  EXPECT_EQ(*h.percentile(0.0), 1.0);
}

TEST(AgeHistogram, RoundsToWholeMillisecondsAndCountsNegativeAsZero) {
  AgeHistogram h;
  h.add(2.4);
  h.add(2.6);
  h.add(-0.3);
  EXPECT_EQ(h.bins().at(2), 1u);
  EXPECT_EQ(h.bins().at(3), 1u);
  EXPECT_EQ(h.bins().at(0), 1u);
}

TEST(AgeHistogram, MergeAddsTheOtherCounts) {
  AgeHistogram a, b;
  a.add(10, 90);
  b.add(200, 10);
  a.merge(b);
  EXPECT_EQ(a.total(), 100u);
  EXPECT_EQ(*a.percentile(0.9), 10.0);
  EXPECT_EQ(*a.percentile(0.95), 200.0);
}

}  // namespace
