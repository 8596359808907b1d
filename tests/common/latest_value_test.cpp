#include "common/rt/latest_value.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace forcelink {
namespace {

struct Pair {
  std::uint64_t a = 0;
  std::uint64_t b = 0;  // always a * 3: a torn read would break it
};

TEST(LatestValue, ReadsTheInitialValueAsNotFresh) {
  LatestValue<int> box(7);
  bool fresh = true;
  EXPECT_EQ(box.read(&fresh), 7);
  EXPECT_FALSE(fresh);
}

TEST(LatestValue, LatestPublishedValueWins) {
  LatestValue<int> box;
  box.publish(1);
  box.publish(2);
  box.publish(3);
  bool fresh = false;
  EXPECT_EQ(box.read(&fresh), 3);
  EXPECT_TRUE(fresh);
  EXPECT_EQ(box.read(&fresh), 3);
  EXPECT_FALSE(fresh);
}

TEST(LatestValue, NeverTearsAndNeverGoesBackUnderConcurrency) {
  LatestValue<Pair> box;
  constexpr std::uint64_t kCount = 200000;
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kCount; ++i) box.publish({i, 3 * i});
  });
  std::uint64_t last = 0;
  while (last < kCount) {
    const Pair p = box.read();
    ASSERT_EQ(p.b, 3 * p.a) << "torn read";
    ASSERT_GE(p.a, last) << "went backwards";
    last = p.a;
  }
  writer.join();
}

}  // namespace
}  // namespace forcelink
