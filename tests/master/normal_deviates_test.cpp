// The operator's deviates are libstdc++'s std::normal_distribution on the same engine, bit for bit: the
// golden recordings of the scripted operator were made with that one (master/operators/normal_deviates.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "master/operators/normal_deviates.hpp"

namespace forcelink::master {
namespace {

TEST(NormalDeviates, AreTheStandardLibrarysNormalDistributionBitForBit) {
#ifndef __GLIBCXX__
  GTEST_SKIP() << "the recordings were made with GCC's libstdc++; another library's normal_distribution "
                  "may use another method";
#endif
  for (const std::uint64_t seed : {1ull, 7ull, 20261222ull}) {
    std::mt19937_64 engine(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    NormalDeviates deviates(seed);
    // 10^6 deviates: several thousand blocks and engine refills, and rejections in every block.
    for (int i = 0; i < 1'000'000; ++i) {
      const double expected = normal(engine), got = deviates.next();
      ASSERT_EQ(std::memcmp(&expected, &got, sizeof got), 0)
          << "seed " << seed << ", deviate " << i << ": " << expected << " against " << got;
    }
  }
}

TEST(NormalDeviates, HaveUnitVariance) {
  // Not a copy of the other test's claim: a method that matched no library would still have to pass this.
  // Over 10^6 deviates the sample variance's standard error is √(2/10⁶) ≈ 0.0014: 0.01 is seven of them.
  NormalDeviates deviates(3);
  double sum = 0.0, squares = 0.0;
  constexpr int kCount = 1'000'000;
  for (int i = 0; i < kCount; ++i) {
    const double d = deviates.next();
    sum += d, squares += d * d;
  }
  const double mean = sum / kCount;
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(squares / kCount - mean * mean, 1.0, 0.01);
}

}  // namespace
}  // namespace forcelink::master
