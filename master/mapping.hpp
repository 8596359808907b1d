#pragma once
// Force mappings of seed 000 (section III) and seed 001's position-position coupling: the handle's motion
// becomes the force demand F_s sent to the slave, and the force F_m the operator must hold against.
//   position-force:  F_s = k·p_m                              (eq. 1)
//   velocity-force:  F_s = c·v_m                              (eq. 5)
//   coupling:        F_s = K_f·(X_m − X_s) + B_f·(Ẋ_m − Ẋ_s)   (seed 001, eqs. 1–2 corrected)
// The device renders −F_m on the handle: F_m = F_s + F_e (eq. 2) for the force mappings; F_m = F_s for the
// coupling, whose spring already carries the environment's force back (adding F_e would count it twice).
#include <string>

#include "common/config/schema.hpp"
#include "common/model/seed_values.hpp"
#include "common/types.hpp"
#include "protocol/messages.hpp"

namespace forcelink::master {

enum class MappingKind { kPositionForce, kVelocityForce, kCoupling };
inline constexpr config::Name<MappingKind> kMappingNames[] = {{"position_force", MappingKind::kPositionForce},
                                                              {"velocity_force", MappingKind::kVelocityForce},
                                                              {"coupling", MappingKind::kCoupling}};

struct MappingConfig {
  MappingKind kind = MappingKind::kVelocityForce;
  double stiffness_npm = 20.0;       ///< k [N/m], position-force
  double damping_nspm = 10.0;        ///< c [N·s/m], velocity-force
  double velocity_cutoff_hz = 30.0;  ///< [Hz] of the velocity estimate from positions
  /// K_f per axis [N·m/rad, or N/m on a prismatic joint] (seed 001, Table 1)
  Vec3 coupling_stiffness = Vec3::Constant(seed::kCouplingStiffnessNmprad);
  Vec3 coupling_damping =
      Vec3::Constant(1e-3);   ///< B_f per axis [N·m·s/rad] (not in Table 1: docs/MODELS.md)
  double engage_below = 0.2;  ///< |F_s| [N] (coupling: [N·m]) under which the handle counts as neutral

  template <class V>
  void visit(V& v) {
    using namespace config;
    choose(v, "kind", kind, kMappingNames, "how handle motion becomes F_s");
    v.number("stiffness_npm", stiffness_npm, non_negative(1e4), "k of position-force, eq. 1 [N/m]");
    v.number("damping_nspm", damping_nspm, non_negative(1e3), "c of velocity-force, eq. 5 [N*s/m]");
    v.number("velocity_cutoff_hz", velocity_cutoff_hz, positive(1e4),
             "cut-off of the velocity estimate [Hz]");
    v.gains3("coupling_stiffness", coupling_stiffness, non_negative(1e5),
             "K_f of the coupling, one for all axes or [x, y, z] [N*m/rad; N/m on a prismatic joint]");
    v.gains3("coupling_damping", coupling_damping, non_negative(1e3),
             "B_f of the coupling, one or [x, y, z] [N*m*s/rad; N*s/m on a prismatic joint]");
    v.number("engage_below", engage_below, positive(1e3),
             "|F_s| under which the handle is neutral [N or N*m]");
  }
};

class Mapping {
 public:
  explicit Mapping(const MappingConfig& c);

  /// F_s for the handle's position p and velocity v, given the slave's last reported state.
  [[nodiscard]] Vec3 demand(const Vec3& p, const Vec3& v, const protocol::EnvFeedback& fb) const noexcept;
  /// F_m: what the operator must hold against (the device renders −F_m).
  [[nodiscard]] Vec3 operator_force(const Vec3& demand, const protocol::EnvFeedback& fb) const noexcept;
  [[nodiscard]] MappingKind kind() const noexcept { return kind_; }
  [[nodiscard]] const MappingConfig& config() const noexcept { return c_; }

 private:
  MappingConfig c_;
  MappingKind kind_;
};

}  // namespace forcelink::master
