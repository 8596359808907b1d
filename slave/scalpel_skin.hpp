#pragma once
// The flying scalpel of seed 000 (eqs. 3–7): a free point mass in 3-D driven by the force demand F_s,
//   m_s·a_s = F_s − B·v_s − F_e                                            (eq. 3/4)
// against skin occupying x < 0 (the surface is the u2–u3 plane at x = 0, u1 = x is its outward normal):
//   F_e,x = min(0, k_e·x + c_e·ẋ)  for x < 0, else 0                       (eq. 6, see docs/MODELS.md)
//   F_e,y = b·ẏ, F_e,z = b·ż         for x < 0, else 0                       (eq. 7)
#include "common/config/schema.hpp"
#include "common/model/substep_rule.hpp"
#include "slave/environment.hpp"

namespace forcelink::slave {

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

class ScalpelSkin final : public Environment {
 public:
  explicit ScalpelSkin(const ScalpelSkinParams& p);

  const EnvState& step(const Vec3& demand, double dt) noexcept override;
  [[nodiscard]] const EnvState& state() const noexcept override { return state_; }
  [[nodiscard]] std::string name() const override { return "scalpel_skin"; }
  [[nodiscard]] ParameterList parameters() const override;
  [[nodiscard]] std::unique_ptr<Environment> fresh() const override;

  /// F_e for a given position and velocity (eqs. 6–7 with the no-pull clamp).
  [[nodiscard]] Vec3 skin_force(const Vec3& x, const Vec3& v) const noexcept;
  /// [J] net energy the skin has taken from the scalpel so far (≥ 0 for a passive contact).
  [[nodiscard]] double skin_energy_absorbed() const noexcept { return absorbed_j_; }
  /// Substeps used for a tick of dt.
  [[nodiscard]] int substeps_for(double dt) const noexcept;

 private:
  /// The skin's law on its side of the surface, wherever x is (the substep split at a crossing needs it).
  [[nodiscard]] Vec3 skin_law(const Vec3& x, const Vec3& v) const noexcept;
  ScalpelSkinParams p_;
  double h_limit_;  // [s] largest substep the dynamics allow (accuracy and passivity)
  EnvState state_;
  double absorbed_j_ = 0.0;
};

}  // namespace forcelink::slave
