#include "common/rt/latency_histogram.hpp"

#include <gtest/gtest.h>

namespace forcelink {
namespace {

TEST(LatencyHistogram, QuantilesOfAUniformRampAreWithinOnePercent) {
  LatencyHistogram h;
  for (std::uint64_t v = 1; v <= 100000; ++v) h.add(v * 100);  // 100 ns … 10 ms
  // The q-quantile of a uniform ramp 100·k, k = 1..100000, is 100·ceil(q·100000).
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    const double exact = 100.0 * q * 100000;
    EXPECT_NEAR(static_cast<double>(h.quantile(q)), exact, exact * 0.01) << q;
  }
  EXPECT_EQ(h.max(), 10'000'000u);
  EXPECT_EQ(h.count(), 100000u);
}

TEST(LatencyHistogram, SmallValuesAreExact) {
  LatencyHistogram h;
  for (int i = 0; i < 10; ++i) h.add(42);
  EXPECT_EQ(h.quantile(0.5), 42u);
}

TEST(LatencyHistogram, CountsTheDurationsAboveAValue) {
  LatencyHistogram h;
  for (std::uint64_t us = 1; us <= 1000; ++us) h.add(us * 1000);  // 1 µs to 1 ms, one each
  // 500 of them are over 500 µs; the 1 % buckets put at most a few of the ones just above into 500's own.
  EXPECT_NEAR(static_cast<double>(h.count_above(500'000)), 500.0, 6.0);
  EXPECT_EQ(h.count_above(1'000'000), 0u);
  EXPECT_EQ(h.count_above(0), 1000u);
}

TEST(LatencyHistogram, EmptyGivesZero) {
  EXPECT_EQ(LatencyHistogram{}.quantile(0.99), 0u);
}

}  // namespace
}  // namespace forcelink

#include "common/rt/clock.hpp"

namespace forcelink {
namespace {

TEST(NextDeadline, AdvancesByOnePeriodWhenOnTime) {
  EXPECT_EQ(next_deadline(1000, 100, 1050), 1100u);
}

TEST(NextDeadline, SkipsMissedDeadlinesAfterAStall) {
  // Due at 1100, but the tick ended at 1350: 1100, 1200 and 1300 are gone; the next one is 1400.
  EXPECT_EQ(next_deadline(1000, 100, 1350), 1400u);
  EXPECT_EQ(next_deadline(1000, 100, 1400), 1500u);  // exactly on a deadline: that one is gone too
}

}  // namespace
}  // namespace forcelink
