#pragma once
// The flying scalpel of seed 000 (eqs. 3–7): a free point mass in 3-D driven by the force demand F_s,
//   m_s·a_s = F_s − B·v_s − F_e                                            (eq. 3/4)
// against skin occupying x < 0 (the surface is the u2–u3 plane at x = 0, u1 = x is its outward normal):
//   F_e,x = min(0, k_e·x + c_e·ẋ)  for x < 0, else 0                       (eq. 6, see docs/MODELS.md)
//   F_e,y = b·ẏ, F_e,z = b·ż         for x < 0, else 0                       (eq. 7)
#include "common/model/scalpel_params.hpp"
#include "slave/model_environment.hpp"

namespace forcelink::slave {

using forcelink::ScalpelSkinParams;

class ScalpelSkin final : public ModelEnvironment {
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
