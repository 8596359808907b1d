#pragma once
// The flying scalpel's parameters (seed 000, eqs. 3–7): the slave's model (slave/scalpel_skin.hpp) and what
// the master's scripted operator believes of it, read from the Welcome by the same keys.
#include "common/config/schema.hpp"
#include "common/model/substep_rule.hpp"
#include "common/types.hpp"

namespace forcelink {

struct ScalpelSkinParams {
  double mass_kg = 0.05;              ///< m_s [kg]
  double free_damping_nspm = 2.0;     ///< B [N·s/m], viscous friction in free motion (seed 000's best: 2)
  double skin_stiffness_npm = 150.0;  ///< k_e [N/m]
  double skin_damping_nspm = 1.5;     ///< c_e [N·s/m]
  double cutting_damping_nspm = 3.0;  ///< b [N·s/m], viscous cutting resistance along the surface
  Vec3 initial_position_m{0.02, 0.0, 0.0};  ///< [m] start 2 cm above the skin
  double max_substep_s = 0.0005;            ///< [s] upper bound on the integrator's substep

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("mass_kg", mass_kg, positive(), "scalpel mass m_s [kg]");
    v.number("free_damping_nspm", free_damping_nspm, non_negative(1e4),
             "viscous friction B in free motion [N*s/m]");
    v.number("skin_stiffness_npm", skin_stiffness_npm, non_negative(1e6), "skin stiffness k_e [N/m]");
    v.number("skin_damping_nspm", skin_damping_nspm, non_negative(1e4), "skin damping c_e [N*s/m]");
    v.number("cutting_damping_nspm", cutting_damping_nspm, non_negative(1e4), "cutting resistance b [N*s/m]");
    v.vec3("initial_position_m", initial_position_m, between(-10, 10),
           "start position [m]; x > 0 is above the skin");
    v.number("max_substep_s", max_substep_s, between(kMinSubstepS, 0.01), "largest integration substep [s]");
    v.require(
        substep_rule_problem(skin_stiffness_npm, free_damping_nspm + skin_damping_nspm + cutting_damping_nspm,
                             mass_kg, max_substep_s),
        "mass_kg");
  }
};

}  // namespace forcelink
