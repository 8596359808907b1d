#include "common/rt/latency_histogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

namespace forcelink {

int LatencyHistogram::bucket_of(std::uint64_t ns) noexcept {
  if (ns < kSubBuckets) return static_cast<int>(ns);
  const int octave = std::bit_width(ns) - 8;  // ns >> octave lands in [128, 256)
  const int sub = static_cast<int>((ns >> octave) - kSubBuckets);
  return std::min((octave + 1) * kSubBuckets + sub, kSubBuckets * kOctaves - 1);
}

std::uint64_t LatencyHistogram::value_of(int bucket) noexcept {
  if (bucket < kSubBuckets) return static_cast<std::uint64_t>(bucket);
  const int octave = bucket / kSubBuckets - 1;
  const int sub = bucket % kSubBuckets;
  return (static_cast<std::uint64_t>(kSubBuckets + sub) << octave) + ((1ull << octave) >> 1);
}

void LatencyHistogram::add(std::uint64_t ns) noexcept {
  ++buckets_[static_cast<std::size_t>(bucket_of(ns))];
  ++count_;
  max_ = std::max(max_, ns);
}

std::uint64_t LatencyHistogram::quantile(double q) const noexcept {
  if (count_ == 0) return 0;
  const auto rank =
      static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < buckets_.size(); ++i) {
    seen += buckets_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) return std::min(value_of(static_cast<int>(i)), max_);
  }
  return max_;
}

std::uint64_t LatencyHistogram::count_above(std::uint64_t ns) const noexcept {
  std::uint64_t above = 0;
  for (std::size_t i = static_cast<std::size_t>(bucket_of(ns)) + 1; i < buckets_.size(); ++i)
    above += buckets_[i];
  return above;
}

void LatencyHistogram::merge(const LatencyHistogram& other) noexcept {
  for (std::size_t i = 0; i < buckets_.size(); ++i) buckets_[i] += other.buckets_[i];
  count_ += other.count_;
  max_ = std::max(max_, other.max_);
}

}  // namespace forcelink
