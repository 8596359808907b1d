// The deterministic link delay (common/trial/delay_line.hpp): whole ticks, jitter that never reorders, the
// same seed the same arrivals.
#include <gtest/gtest.h>

#include <vector>

#include "common/trial/delay_line.hpp"

namespace forcelink {
namespace {

std::vector<int> received(DelayLine<int>& line, int n) {
  std::vector<int> out;
  for (int i = 1; i <= n; ++i) out.push_back(line.pass(i));
  return out;
}

TEST(DelayLine, WithoutJitterEveryMessageArrivesExactlyItsTicksLater) {
  DelayLine<int> none(0, 0, 1, -1);
  EXPECT_EQ(received(none, 4), (std::vector<int>{1, 2, 3, 4}));
  DelayLine<int> three(3, 0, 1, -1);
  EXPECT_EQ(received(three, 7), (std::vector<int>{-1, -1, -1, 1, 2, 3, 4}));  // the initial value meanwhile
}

TEST(DelayLine, JitterDelaysButNeverReordersAndStaysWithinItsBounds) {
  DelayLine<int> line(5, 4, 7, 0);
  int previous = 0;
  bool held = false, skipped = false;
  for (int k = 1; k <= 5000; ++k) {
    const int got = line.pass(k);
    ASSERT_GE(got, previous) << "reordered at tick " << k;  // never older than what was held
    if (k > 10) {
      ASSERT_GE(k - got, 5) << "earlier than the constant delay";
      ASSERT_LE(k - got, 9) << "later than delay + jitter";
    }
    held |= got == previous;
    skipped |= got > previous + 1;
    previous = got;
  }
  EXPECT_TRUE(held);     // a late message holds the one before
  EXPECT_TRUE(skipped);  // and some arrive together: the newest wins
}

TEST(DelayLine, TheSameSeedGivesTheSameArrivalsAndAnotherSeedOthers) {
  DelayLine<int> a(2, 6, 42, 0), b(2, 6, 42, 0), c(2, 6, 43, 0);
  const auto ra = received(a, 2000), rb = received(b, 2000), rc = received(c, 2000);
  EXPECT_EQ(ra, rb);
  EXPECT_NE(ra, rc);
}

}  // namespace
}  // namespace forcelink
