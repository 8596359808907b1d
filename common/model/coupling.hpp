#pragma once
// Seed 001's position-position coupling (eqs. 1–2 corrected; docs/MODELS.md, "The coupling"), the one law
// wherever the coupling is closed — the master's mapping (from the slave's last reported state) or the
// slave's core (from its own state of this tick, docs/MODELS.md, "Where the coupling is closed"):
//   F = K_f·(X_m − X_s) + B_f·(Ẋ_m − Ẋ_s)   per axis,
// with X_m, Ẋ_m the master's point and rate in the slave's frame and X_s, Ẋ_s the slave's.
#include "common/types.hpp"

namespace forcelink {

/// The coupling's gains, per axis.
struct CouplingGains {
  const Vec3& stiffness;  ///< K_f [N·m/rad; N/m on a prismatic joint]
  const Vec3& damping;    ///< B_f [N·m·s/rad; N·s/m]
};

/// The coupling's force [N·m, or N] on the slave (the master renders its reaction).
inline Vec3 coupling_force(const CouplingGains& g, const Vec3& master_position, const Vec3& master_velocity,
                           const Vec3& slave_position, const Vec3& slave_velocity) noexcept {
  return g.stiffness.cwiseProduct(master_position - slave_position) +
         g.damping.cwiseProduct(master_velocity - slave_velocity);
}

}  // namespace forcelink
