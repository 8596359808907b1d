#pragma once
// A fixed-size log-linear histogram of durations in ns (1 % resolution from 1 µs to ~70 s): add() never
// allocates, so it can sit in a real-time loop; percentiles are read afterwards.
#include <array>
#include <cstdint>

namespace forcelink {

class LatencyHistogram {
 public:
  void add(std::uint64_t ns) noexcept;
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] std::uint64_t max() const noexcept { return max_; }
  /// [ns] the q-quantile (0 ≤ q ≤ 1), accurate to about 1 %; 0 when empty.
  [[nodiscard]] std::uint64_t quantile(double q) const noexcept;
  void merge(const LatencyHistogram& other) noexcept;
  /// How many durations were longer than `ns` (to the bucket's 1 %: those in ns's own bucket are not).
  [[nodiscard]] std::uint64_t count_above(std::uint64_t ns) const noexcept;

 private:
  static constexpr int kSubBuckets = 128;  // per power of two: resolution 1/128 < 1 %
  static constexpr int kOctaves = 40;
  static int bucket_of(std::uint64_t ns) noexcept;
  static std::uint64_t value_of(int bucket) noexcept;

  std::array<std::uint64_t, kSubBuckets * kOctaves> buckets_{};
  std::uint64_t count_ = 0;
  std::uint64_t max_ = 0;
};

}  // namespace forcelink
