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
