// Levison's remnant as the model defines it (Levison, Baron & Kleinman 1969; Kleinman, Baron & Levison
// 1970): a noise ratio ρ is the noise's power density relative to the signal's variance, V = π·ρ·σ²
// [signal²·s] — the autocovariance of the white noise is V·δ(t). A process correlated over τ ≪ the window
// has the same low-frequency density when ∫ autocovariance dt = V; so the variance of the noise's integral
// over T ≫ τ grows as V·T. Measured here from the process itself, not from its own formula.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "master/operators/scripted_operator.hpp"

namespace forcelink::master {
namespace {

/// Var(∫_block n dt) / T over blocks of T seconds, averaged over the three axes: the two-sided density
/// at zero frequency [signal²·s], minus the OU's finite-window bias (1 − τ/T·(1 − e^{−T/τ})).
template <class Signal>
double low_frequency_density(RelativeNoise& noise, const Signal& signal, double dt, double tau) {
  NormalDeviates normal(11);
  constexpr double kBlockS = 5.0;
  const int per_block = static_cast<int>(std::lround(kBlockS / dt));
  for (int k = 0; k < static_cast<int>(10.0 / dt); ++k) noise.step(signal(k * dt), dt, normal);
  double sum_sq = 0;
  constexpr int kBlocks = 400;
  for (int b = 0; b < kBlocks; ++b) {
    Vec3 integral = Vec3::Zero();
    for (int k = 0; k < per_block; ++k)
      integral += dt * noise.step(signal((b * per_block + k) * dt), dt, normal);
    sum_sq += integral.squaredNorm() / 3.0;
  }
  const double bias = 1.0 - tau / kBlockS * (1.0 - std::exp(-kBlockS / tau));
  return sum_sq / kBlocks / kBlockS / bias;
}

TEST(OperatorNoise, ObservationNoiseHasLevisonsDensityPiRhoTimesTheErrorsMeanSquare) {
  // A steady error of 10 mm: its mean square (about zero, as an error is seen) is 1e-4 m².
  constexpr double rho = 0.01, tau = 0.1, dt = 0.002, mean_square = 1e-4;
  RelativeNoise noise(rho, tau, false);
  const double density = low_frequency_density(
      noise, [](double) { return Vec3::Constant(0.01); }, dt, tau);
  // V = π·0.01·1e-4 = 3.14e-6 m²·s; 400 blocks × 3 axes give a standard error of about 4 %.
  EXPECT_NEAR(density / (std::numbers::pi * rho * mean_square), 1.0, 0.15) << "density " << density;
}

TEST(OperatorNoise, MotorNoiseHasLevisonsDensityPiRhoTimesTheControlsVariance) {
  // A control swinging ±20 mm at 5 Hz about 3 mm: its variance about the running mean is 0.02²/2 m².
  constexpr double rho = 0.003, tau = 0.2, dt = 0.002, variance = 0.02 * 0.02 / 2;
  RelativeNoise noise(rho, tau, true);
  const auto control = [](double t) {
    return Vec3::Constant(0.003 + 0.02 * std::sin(2 * std::numbers::pi * 5 * t));
  };
  const double density = low_frequency_density(noise, control, dt, tau);
  EXPECT_NEAR(density / (std::numbers::pi * rho * variance), 1.0, 0.15) << "density " << density;
}

}  // namespace
}  // namespace forcelink::master
