#include "analysis/twoport.hpp"

#include <gtest/gtest.h>

namespace forcelink::analysis {
namespace {

TwoPortConfig pure_spring(double K) {
  TwoPortConfig c;
  c.master = {0, 0};
  c.slave = {0, 0};
  c.coupling_stiffness = K;
  c.coupling_damping = 0;
  return c;
}

TEST(TwoPort, APureCouplingSpringHasTheClosedFormHybridMatrix) {
  // Massless, frictionless arms joined by a spring K: F_h = F_e (h12 = 1), V_e = V_h − s·F_e/K
  // (h21 = −1, h22 = s/K = jω/K), and no impedance of its own (h11 = 0).
  const double K = 2.0;
  for (double f : {0.1, 1.0, 10.0, 100.0}) {
    const double w = 2 * M_PI * f;
    const HybridPoint p = hybrid_at(pure_spring(K), w);
    EXPECT_NEAR(std::abs(p.h11), 0.0, 1e-12) << f;
    EXPECT_NEAR(std::abs(p.h12 - 1.0), 0.0, 1e-12) << f;
    EXPECT_NEAR(std::abs(p.h21 + 1.0), 0.0, 1e-12) << f;
    EXPECT_NEAR(std::abs(p.h22 - Complex(0, w / K)), 0.0, 1e-12) << f;
  }
}

TEST(TwoPort, TheTableOneModelIsNearlyIdealAtLowFrequency) {
  // At 0.01 Hz the coupling (K_f/ω ≈ 16 N·m·s/rad) dwarfs the slave's Z_s (≈ B_e = 6·10⁻⁵): h12 ≈ 1 − Z_s/C.
  const HybridPoint p = hybrid_at(TwoPortConfig{}, 2 * M_PI * 0.01);
  EXPECT_NEAR(std::abs(p.h12), 1.0, 1e-4);
  EXPECT_NEAR(std::abs(p.h21), 1.0, 1e-4);
  // h11 → Z_m + Z_s at low frequency: the operator feels the two arms' friction, B_m + B_e.
  EXPECT_NEAR(p.h11.real(), 2 * 60.9408e-6, 1e-7);
}

TEST(TwoPort, TransmittedImpedanceOfAnIdealLinkIsTheEnvironment) {
  // A very stiff spring between massless arms: the operator feels Z_e itself.
  TwoPortConfig c = pure_spring(1e9);
  const HybridPoint p = hybrid_at(c, 2 * M_PI * 1.0);
  EXPECT_NEAR(std::abs(p.transmitted - p.environment) / std::abs(p.environment), 0.0, 1e-4);
}

TEST(TwoPort, SweepCoversTheGridInclusively) {
  TwoPortConfig c;
  c.frequency = {1.0, 100.0, 5};
  const auto s = hybrid_sweep(c);
  ASSERT_EQ(s.size(), 11u);  // two decades × 5 points + the end
  EXPECT_NEAR(s.front().frequency_hz, 1.0, 1e-12);
  EXPECT_NEAR(s.back().frequency_hz, 100.0, 1e-9);
}

}  // namespace
}  // namespace forcelink::analysis
