#include "master/operators/normal_deviates.hpp"

#include <cmath>

namespace forcelink::master {

double NormalDeviates::uniform() noexcept {
  const std::uint64_t w = engine_();
  // Both halves convert exactly; their sum is rounded once, to the double nearest w: the conversion of w
  // itself, without the branch a conversion from unsigned 64 bits takes on the top bit.
  const double word = static_cast<double>(static_cast<std::uint32_t>(w >> 32)) * 0x1p32 +
                      static_cast<double>(static_cast<std::uint32_t>(w));
  const double u = word * 0x1p-64;  // exact: a power of two
  return u < 1.0 ? u : 0x1.fffffffffffffp-1;  // w within 2¹⁰ of 2⁶⁴ rounds to 1: the largest below it
}

void NormalDeviates::refill() noexcept {
  for (std::size_t n = 0; n < kBlock; n += 2) {
    double x = 0.0, y = 0.0, r2 = 0.0;
    do {
      x = 2.0 * uniform() - 1.0;
      y = 2.0 * uniform() - 1.0;
      r2 = x * x + y * y;
    } while (r2 > 1.0 || r2 == 0.0);
    const double m = std::sqrt(-2.0 * std::log(r2) / r2);
    // "+ 0.0" as a deviate of mean 0 is formed: it turns the −0 of r² = 1 into +0, the same bits.
    block_[n] = y * m + 0.0;
    block_[n + 1] = x * m + 0.0;
  }
  at_ = 0;
}

}  // namespace forcelink::master
