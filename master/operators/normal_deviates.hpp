#pragma once
// The scripted operator's standard normal deviates (docs/OPERATOR_MODEL.md: Levison's noise), drawn a block
// at a time. One std::normal_distribution call per deviate was a third of an in-process replay step
// (issue 36): each call waits on its own logarithm, square root and division, and converts the engine's
// 64 bits with a branch that goes either way at random. A block's pairs are independent of each other, so
// the processor overlaps them, and the conversion here has no branch.
//
// The numbers are those std::normal_distribution<double>(0, 1) of GCC's libstdc++ gives on the same
// std::mt19937_64, in the same order (tests/master/normal_deviates_test.cpp compares them), so recordings
// and golden digests did not change; they no longer depend on the standard library's choice of method.
// The method is Marsaglia's polar method: uniforms u = w·2⁻⁶⁴ from the engine's words w (1 − 2⁻⁵³ where w
// rounds to 2⁶⁴), x = 2u₁ − 1 and y = 2u₂ − 1 until 0 < r² = x² + y² ≤ 1, then y·m and x·m, in that order,
// with m = √(−2·ln r² / r²).
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>

namespace forcelink::master {

class NormalDeviates {
 public:
  explicit NormalDeviates(std::uint64_t seed) : engine_(seed) {}
  /// The next deviate of the sequence.
  double next() noexcept {
    if (at_ == block_.size()) refill();
    return block_[at_++];
  }

 private:
  void refill() noexcept;
  /// u in [0, 1): the engine's next word times 2⁻⁶⁴, rounded as a conversion of the whole word rounds it.
  double uniform() noexcept;

  static constexpr std::size_t kBlock = 64;  // deviates drawn at a time (pairs: even)
  std::mt19937_64 engine_;
  std::array<double, kBlock> block_{};
  std::size_t at_ = kBlock;  // the next unread deviate; kBlock: none left
};

}  // namespace forcelink::master
