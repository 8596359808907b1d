#pragma once
// The integrators' one substep rule (docs/MODELS.md, "Integrator"), for the scalpel and the rotary arms.
// Semi-implicit Euler is stable for ω·h < 2 and rate·h < 2; for accuracy we keep ω·h ≤ 0.1 and
// rate·h ≤ 0.1, where ω² = stiffness / inertia and rate = Σ damping / inertia, and h ≤ the configured cap.
// A model whose rule asks for a substep below kMinSubstepS is not well posed for a real-time loop (at 1 kHz
// it would take over 1000 substeps a tick): the config loader refuses it (`substep_rule_problem`).
#include <algorithm>
#include <cmath>
#include <string>

namespace forcelink {

inline constexpr double kMinSubstepS = 1e-6;

/// [s] the largest substep the rule allows for a mode of ω² [1/s²] and rate [1/s]: a model whose modes
/// have inertias in different units (a joint's kg·m², a slide's kg) takes each mode's ratios itself.
inline double substep_limit_of_rates(double omega2, double rate, double max_substep_s) noexcept {
  const double omega = std::sqrt(omega2);
  double h = max_substep_s;
  if (omega > 0) h = std::min(h, 0.1 / omega);
  if (rate > 0) h = std::min(h, 0.1 / rate);
  return h;
}

/// [s] the largest substep the rule allows, stiffness and damping over an inertia in consistent units.
inline double substep_limit(double stiffness, double damping, double inertia, double max_substep_s) noexcept {
  return substep_limit_of_rates(stiffness / inertia, damping / inertia, max_substep_s);
}

/// Substeps for a tick of dt [s] at most h_limit [s] long (the 1e-9 keeps dt = n·h_limit at n, not n + 1).
inline int substep_count(double dt, double h_limit) noexcept {
  return std::max(1, static_cast<int>(std::ceil(dt / h_limit - 1e-9)));
}

/// Empty when the rule gives a substep of at least kMinSubstepS; otherwise why not, for the config error.
inline std::string substep_rule_problem(double stiffness, double damping, double inertia,
                                        double max_substep_s) {
  const double h = substep_limit(stiffness, damping, inertia, max_substep_s);
  if (std::isfinite(h) && h >= kMinSubstepS) return "";
  return "the model is too stiff or too damped for its inertia: the integrator would need substeps of " +
         std::to_string(h) +
         " s (< 1e-6 s; stiffness/inertia must be <= 1e10 1/s^2, damping/inertia <= 1e5 1/s, "
         "max_substep_s >= 1e-6)";
}

}  // namespace forcelink
