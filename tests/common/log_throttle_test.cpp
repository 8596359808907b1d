#include "common/log/log_throttle.hpp"

#include <gtest/gtest.h>

namespace forcelink {
namespace {

constexpr std::uint64_t kMs = 1'000'000;
constexpr std::uint64_t kSecond = LogThrottle::kWindowNs;

std::string peer_name(int i) {
  std::string name = "10.0.1.";
  name += std::to_string(i);
  return name;
}

TEST(LogThrottle, OneLinePerPeerAndKindASecondThenASummary) {
  LogThrottle t({/*lines_per_key=*/1, /*lines_total=*/8, /*max_keys=*/16});
  EXPECT_TRUE(t.allow("10.0.0.7", "bad magic", 0).write);
  for (int i = 1; i < 100; ++i) EXPECT_FALSE(t.allow("10.0.0.7", "bad magic", i * kMs).write);
  // The next second's first line comes with the last second's count, to be written first.
  const auto v = t.allow("10.0.0.7", "bad magic", kSecond);
  EXPECT_TRUE(v.write);
  ASSERT_TRUE(v.summary);
  EXPECT_EQ(v.summary->suppressed, 99u);
  EXPECT_EQ(LogThrottle::text(*v.summary), "99 more 'bad magic' from 10.0.0.7 in the last second");
}

TEST(LogThrottle, PeersAndKindsCountApart) {
  LogThrottle t({1, 8, 16});
  EXPECT_TRUE(t.allow("a", "bad magic", 0).write);
  EXPECT_TRUE(t.allow("b", "bad magic", 0).write);
  EXPECT_TRUE(t.allow("a", "server full", 0).write);
  EXPECT_FALSE(t.allow("a", "bad magic", 1).write);
}

TEST(LogThrottle, AllPeersTogetherAreCappedToo) {
  LogThrottle t({1, 3, 100});
  int written = 0;
  for (int peer = 0; peer < 50; ++peer) written += t.allow(peer_name(peer), "bad magic", 0).write;
  EXPECT_EQ(written, 3);
}

TEST(LogThrottle, AFloodThatStopsIsSummarisedWhenItsSecondEnds) {
  LogThrottle t({1, 8, 16});
  (void)t.allow("a", "bad magic", 0);
  (void)t.allow("a", "bad magic", 10 * kMs);
  (void)t.allow("a", "bad magic", 20 * kMs);
  ASSERT_EQ(t.next_due_ns(), kSecond);
  EXPECT_TRUE(t.take_due(kSecond - 1).empty());
  const auto due = t.take_due(kSecond);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].suppressed, 2u);
  EXPECT_EQ(t.keys(), 0u);
  EXPECT_FALSE(t.next_due_ns());
}

TEST(LogThrottle, QuietKeysAreForgottenAndNotSummarised) {
  LogThrottle t({1, 8, 16});
  (void)t.allow("a", "bad magic", 0);
  EXPECT_FALSE(t.next_due_ns());
  EXPECT_TRUE(t.take_due(2 * kSecond).empty());
  EXPECT_EQ(t.keys(), 0u);
}

TEST(LogThrottle, PeersBeyondTheTableCountAsOtherPeers) {
  LogThrottle t({1, 100, 2});
  (void)t.allow("a", "k", 0);
  (void)t.allow("b", "k", 0);
  EXPECT_TRUE(t.allow("c", "k", 0).write);    // the first of the overflow is written as "other peers"
  EXPECT_FALSE(t.allow("d", "k", 0).write);
  EXPECT_EQ(t.keys(), 3u);                    // a, b, "other peers": the table does not grow with peers
  const auto due = t.take_due(kSecond);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].peer, LogThrottle::kOtherPeers);
  EXPECT_EQ(due[0].suppressed, 1u);
}

TEST(LogThrottle, ManySummariesAtOnceFoldIntoTheTotal) {
  LogThrottle t({1, 4, 100});
  for (int peer = 0; peer < 20; ++peer)
    for (int i = 0; i < 3; ++i) (void)t.allow(peer_name(peer), "k", 0);
  const auto due = t.take_due(kSecond);
  ASSERT_EQ(due.size(), 4u);  // lines_total: 3 by name, then the rest
  EXPECT_EQ(due.back().peer, LogThrottle::kOtherPeers);
  std::uint64_t total = 0;
  for (const auto& s : due) total += s.suppressed;
  // 60 lines, of which 4 were written (lines_total); every other one is in a summary.
  EXPECT_EQ(total, 56u);
}

TEST(LogThrottle, TenThousandBadMagicLinesInThreeSecondsWriteFewLines) {
  LogThrottle t;  // the defaults the servers use
  std::size_t lines = 0;
  for (std::uint64_t i = 0; i < 10'000; ++i) {
    const auto v = t.allow("127.0.0.1", "bad magic", i * 300'000);  // 3 s / 10 000 = 0.3 ms apart
    lines += v.write + v.summary.has_value();
  }
  lines += t.take_due(10 * kSecond).size();
  // One line a second for 3 s and the summary of each second: 6.
  EXPECT_EQ(lines, 6u);
}

}  // namespace
}  // namespace forcelink
