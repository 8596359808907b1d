// The disturbance observer against its closed form: with the joint's J and B right, d̂ is the true
// disturbance through p³/(s + p)³ (docs/MODELS.md). The true arm (the slave arm of Table 1 against its wall)
// is integrated finely; the observer sees its angle once a millisecond, quantised as a 16-bit ±10 V input
// would give it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/model/disturbance_observer.hpp"
#include "common/model/rotary_arm.hpp"

using namespace forcelink;

namespace {
constexpr double kTick = 0.001;
constexpr int kFine = 1000;  // fine steps a tick for the true arm and the reference filter
const double kLsbRad = 0.3 * 20.0 / 65535;

struct Outcome {
  double worst_error = 0, peak = 0, final_error = 0;
};

/// τ(t) pushes the arm into the wall and partly back, for `seconds`.
Outcome observe(double pole_hz, double inertia_error, double seconds, bool quantise) {
  RotaryArmParams arm_params;  // the slave arm, wall at 0.3 rad
  RotaryArm arm(arm_params);
  DisturbanceObserverParams p;
  p.inertia_kgm2 = arm_params.inertia_kgm2 * inertia_error;
  p.friction_nms = arm_params.friction_nms;
  p.pole_hz = pole_hz;
  DisturbanceObserver dob(p);
  dob.reset(arm.angle());
  const double w = 2 * std::numbers::pi * pole_hz;
  double lag[3] = {0, 0, 0};  // the reference: the true wall torque through three first-order lags
  Outcome r;
  const int ticks = static_cast<int>(seconds / kTick);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kTick;
    const double torque = 1.2 + 1.0 * std::sin(2 * std::numbers::pi * 2.0 * t);  // [N·m]: 0.2..2.2
    for (int i = 0; i < kFine; ++i) {
      arm.step(torque, kTick / kFine);
      double in = arm.wall_torque(arm.angle(), arm.rate());
      for (double& y : lag) {
        y += (in - y) * (1 - std::exp(-w * kTick / kFine));
        in = y;
      }
    }
    const double measured = quantise ? std::round(arm.angle() / kLsbRad) * kLsbRad : arm.angle();
    dob.update(torque, measured, kTick);
    r.worst_error = std::max(r.worst_error, std::abs(dob.disturbance() - lag[2]));
    r.peak = std::max(r.peak, std::abs(lag[2]));
    r.final_error = std::abs(dob.disturbance() - arm.wall_torque(arm.angle(), arm.rate()));
  }
  return r;
}
}  // namespace

TEST(DisturbanceObserver, IsTheTrueTorqueThroughThreeLagsAtItsPole) {
  for (double pole : {10.0, 30.0, 60.0}) {
    const Outcome r = observe(pole, 1.0, 2.0, false);
    std::printf("pole %.0f Hz: worst |d_hat - p^3/(s+p)^3 d| = %.2e N*m of a peak %.2f\n", pole,
                r.worst_error, r.peak);
    EXPECT_GT(r.peak, 1.0);                   // the arm pressed on the wall
    EXPECT_LT(r.worst_error, 0.01 * r.peak);  // within 1 %: sampling and substeps only
  }
}

TEST(DisturbanceObserver, QuantisedAnglesAddOnlySmallNoise) {
  const Outcome exact = observe(30.0, 1.0, 2.0, false), quantised = observe(30.0, 1.0, 2.0, true);
  std::printf("quantised: worst %.2e N*m (exact angles: %.2e)\n", quantised.worst_error, exact.worst_error);
  EXPECT_LT(quantised.worst_error, 0.02 * quantised.peak);
}

TEST(DisturbanceObserver, AWrongInertiaShowsOnlyWhileTheArmAccelerates) {
  // J 50 % off: d̂ errs by ΔJ·θ̈ while the arm accelerates; the slow 2 Hz push keeps θ̈ small on the wall.
  const Outcome r = observe(30.0, 1.5, 2.0, false);
  EXPECT_LT(r.worst_error, 0.05 * r.peak) << r.worst_error;
}
