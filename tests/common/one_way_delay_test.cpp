#include "common/net/one_way_delay.hpp"

#include <gtest/gtest.h>

namespace forcelink {
namespace {

TEST(OneWayDelay, MeasuresQueueingWithoutSynchronisedClocks) {
  OneWayDelay d;
  const std::uint64_t offset = 5'000'000'000ull;  // the peer's clock is 5 s behind ours
  // Frames every 1 ms, 30 us on the wire; then a queue builds up to 40 ms and drains.
  for (std::uint64_t k = 0; k < 100; ++k)
    EXPECT_EQ(d.excess_ns(k * 1'000'000, offset + k * 1'000'000 + 30'000), 0u);
  const std::uint64_t sent = 100 * 1'000'000;
  const std::uint64_t excess = d.excess_ns(sent, offset + sent + 30'000 + 40'000'000);
  EXPECT_NEAR(static_cast<double>(excess), 40e6, 20e3);  // minus at most the drift allowance over 100 ms
  EXPECT_EQ(d.excess_ns(sent + 1'000'000, offset + sent + 1'000'000 + 30'000), 0u);
}

TEST(OneWayDelay, FollowsClocksThatDriftApartButNotAStandingQueue) {
  OneWayDelay d;
  // Our clock runs 50 ppm faster than the peer's: one-way samples grow 50 ns per ms.
  std::uint64_t last = 0;
  for (std::uint64_t k = 0; k < 600'000; ++k) last = d.excess_ns(k * 1'000'000, k * 1'000'050 + 30'000);
  EXPECT_LT(last, 1'000u) << "10 minutes of drift taken for queueing";
  // A queue of 25 ms that stands for 10 s is still seen as 24 ms or more of queueing at its end.
  for (std::uint64_t k = 600'000; k < 610'000; ++k)
    last = d.excess_ns(k * 1'000'000, k * 1'000'050 + 25'030'000);
  EXPECT_GT(last, 24'000'000u);
}

}  // namespace
}  // namespace forcelink
