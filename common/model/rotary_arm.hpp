#pragma once
// One rotary joint: inertia J, viscous friction B, and an optional wall of stiffness K and damping C beyond
// the angle θ_w. The 1-DOF arms of seed 001 (Table 1): the slave arm (J = m_e, B = B_e, wall K_e) and the
// master arm (J = m_m, B = B_m, no wall) are both this stepper:
//   J·θ̈ = τ − B·θ̇ − τ_w,   τ_w = max(0, K·(θ − θ_w) + C·θ̇) for θ > θ_w, else 0
// τ_w is the torque the arm exerts on the wall (the wall pushes the arm back with −τ_w).
#include <algorithm>
#include <cmath>

#include "common/config/schema.hpp"
#include "common/model/contact_substep.hpp"
#include "common/model/seed_values.hpp"
#include "common/model/substep_rule.hpp"

namespace forcelink {

struct RotaryArmParams {
  double inertia_kgm2 = seed::kSlaveInertiaKgm2;              ///< J [kg·m²] (Table 1: m_e)
  double friction_nms = seed::kFrictionNms;                   ///< B [N·m·s/rad] (Table 1: B_e)
  double wall_stiffness_nmprad = seed::kWallStiffnessNmprad;  ///< K [N·m/rad] (Table 1: K_e); 0 = no wall
  double wall_damping_nms = 1.8e-3;  ///< C [N·m·s/rad]: damping ratio ≈ 0.3 against K and J
  double wall_angle_rad = 0.3;       ///< θ_w [rad]
  double initial_angle_rad = 0.0;    ///< θ(0) [rad]
  double max_substep_s = 0.0001;     ///< [s] upper bound on the integrator's substep

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("inertia_kgm2", inertia_kgm2, positive(), "rotational inertia J [kg*m^2]");
    v.number("friction_nms", friction_nms, non_negative(), "viscous friction B [N*m*s/rad]");
    v.number("wall_stiffness_nmprad", wall_stiffness_nmprad, non_negative(1e6),
             "wall stiffness K [N*m/rad], 0 = none");
    v.number("wall_damping_nms", wall_damping_nms, non_negative(1e3), "wall damping C [N*m*s/rad]");
    v.number("wall_angle_rad", wall_angle_rad, between(-6.3, 6.3), "angle where the wall begins [rad]");
    v.number("initial_angle_rad", initial_angle_rad, between(-6.3, 6.3), "initial angle [rad]");
    v.number("max_substep_s", max_substep_s, between(kMinSubstepS, 0.01), "largest integration substep [s]");
    v.require(substep_rule_problem(wall_stiffness_nmprad, friction_nms + wall_damping_nms, inertia_kgm2,
                                   max_substep_s),
              "inertia_kgm2");
  }
};

class RotaryArm {
 public:
  explicit RotaryArm(const RotaryArmParams& p) : p_(p), angle_(p.initial_angle_rad) {
    h_limit_ = substep_limit(p.wall_stiffness_nmprad, p.friction_nms + p.wall_damping_nms, p.inertia_kgm2,
                             p.max_substep_s);
  }

  [[nodiscard]] double wall_torque(double angle, double rate) const noexcept {
    return has_wall() && angle > p_.wall_angle_rad ? wall_law(angle, rate) : 0.0;
  }

  /// Advances by dt [s] under the torque τ [N·m], semi-implicit Euler in substeps split where the arm
  /// meets or leaves the wall (common/model/contact_substep.hpp).
  void step(double torque, double dt) noexcept {
    const int n = substep_count(dt, h_limit_);
    const double h = dt / n;
    const auto piece = [&](Motion m, double step, bool at_wall) {
      const double wall = at_wall ? wall_law(m.angle, m.rate) : 0.0;
      m.rate += step * (torque - p_.friction_nms * m.rate - wall) / p_.inertia_kgm2;
      m.angle += step * m.rate;
      return m;
    };
    // The wall's side is θ > θ_w; without a wall there is no other side.
    const auto gap = [&](const Motion& m) { return has_wall() ? p_.wall_angle_rad - m.angle : 1.0; };
    Motion m{angle_, rate_};
    for (int i = 0; i < n; ++i) m = contact_substep(m, h, piece, gap);
    angle_ = m.angle;
    rate_ = m.rate;
  }

  [[nodiscard]] double angle() const noexcept { return angle_; }  ///< θ [rad]
  [[nodiscard]] double rate() const noexcept { return rate_; }    ///< θ̇ [rad/s]
  [[nodiscard]] double substep() const noexcept { return h_limit_; }
  [[nodiscard]] const RotaryArmParams& params() const noexcept { return p_; }

 private:
  struct Motion {
    double angle, rate;
  };
  [[nodiscard]] bool has_wall() const noexcept { return p_.wall_stiffness_nmprad > 0; }
  /// The wall's law on its side, wherever the arm is. Clamped so the wall never pulls the arm back in when
  /// it leaves fast (same rule as the skin).
  [[nodiscard]] double wall_law(double angle, double rate) const noexcept {
    return std::max(0.0, p_.wall_stiffness_nmprad * (angle - p_.wall_angle_rad) + p_.wall_damping_nms * rate);
  }

  RotaryArmParams p_;
  double h_limit_ = 0.0;
  double angle_ = 0.0;
  double rate_ = 0.0;
};

}  // namespace forcelink
