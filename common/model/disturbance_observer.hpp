#pragma once
// A disturbance observer for one joint of known inertia J and viscous friction B, from its measured angle
// and the torque applied to it (docs/MODELS.md, "Disturbance observer"). The model, with the unknown
// torque d the joint exerts on its environment (a wall, the operator, unmodelled friction):
//   θ̇ = ω,   J·ω̇ = τ − B·ω − d,   ḋ = 0
// The observer (an extended-state, Luenberger form) with all three poles at −p:
//   θ̂' = ω̂ + l1·e,   ω̂' = (τ − B·ω̂ − d̂)/J + l2·e,   d̂' = −l3·e,   e = θ − θ̂
//   l1 = 3p − B/J,   l2 = 3p² − l1·B/J,   l3 = J·p³
// gives d̂ = p³/(s + p)³ · d exactly when J and B are right: the true torque through three first-order lags
// (−3 dB at 0.51·p), with ω̂ as a by-product — no numerical differentiation of a quantised angle.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/config/schema.hpp"

namespace forcelink {

struct DisturbanceObserverParams {
  double inertia_kgm2 = 2.584e-6;    ///< J [kg·m²] the joint's model
  double friction_nms = 60.9408e-6;  ///< B [N·m·s/rad]
  double pole_hz = 30.0;             ///< p/2π [Hz]: the observer's triple pole

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("inertia_kgm2", inertia_kgm2, positive(), "the joint's inertia J in the observer [kg*m^2]");
    v.number("friction_nms", friction_nms, non_negative(), "the joint's viscous friction B [N*m*s/rad]");
    v.number("pole_hz", pole_hz, between(0.1, 1000),
             "the observer's triple pole [Hz]; its -3 dB bandwidth is 0.51 of it");
  }
};

class DisturbanceObserver {
 public:
  explicit DisturbanceObserver(const DisturbanceObserverParams& p)
      : j_(p.inertia_kgm2), b_over_j_(p.friction_nms / p.inertia_kgm2), p_(2 * std::numbers::pi * p.pole_hz) {
    l1_ = 3 * p_ - b_over_j_;
    l2_ = 3 * p_ * p_ - l1_ * b_over_j_;
    l3_ = j_ * p_ * p_ * p_;
    // Explicit Euler in substeps short against the poles and the friction's rate.
    h_limit_ = 0.05 / std::max(p_, b_over_j_);
  }

  /// Starts at rest at `angle` with no disturbance.
  void reset(double angle) noexcept {
    angle_ = last_measured_ = angle;
    rate_ = disturbance_ = 0;
  }

  /// Advances by dt [s], over which `torque` [N·m] was applied and at whose end the angle read `measured`
  /// [rad]; between the last reading and this one the angle is taken as linear.
  void update(double torque, double measured, double dt) noexcept {
    const int n = std::max(1, static_cast<int>(std::ceil(dt / h_limit_ - 1e-9)));
    const double h = dt / n;
    for (int i = 1; i <= n; ++i) {
      const double theta = last_measured_ + (measured - last_measured_) * (i - 0.5) / n;
      const double e = theta - angle_;
      const double da = rate_ + l1_ * e;
      const double dr = (torque - disturbance_) / j_ - b_over_j_ * rate_ + l2_ * e;
      const double dd = -l3_ * e;
      angle_ += h * da;
      rate_ += h * dr;
      disturbance_ += h * dd;
    }
    last_measured_ = measured;
  }

  [[nodiscard]] double angle() const noexcept { return angle_; }              ///< θ̂ [rad]
  [[nodiscard]] double rate() const noexcept { return rate_; }                ///< ω̂ [rad/s]
  [[nodiscard]] double disturbance() const noexcept { return disturbance_; }  ///< d̂ [N·m]
  [[nodiscard]] double pole_rad_s() const noexcept { return p_; }

 private:
  double j_, b_over_j_, p_;
  double l1_ = 0, l2_ = 0, l3_ = 0, h_limit_ = 0;
  double angle_ = 0, rate_ = 0, disturbance_ = 0, last_measured_ = 0;
};

}  // namespace forcelink
