#pragma once
// Force mappings of seed 000 (section III) and seed 001's position-position coupling: the handle's motion
// becomes the force demand F_s sent to the slave, and the force F_m the operator must hold against.
//   position-force:  F_s = k·p_m                              (eq. 1)
//   velocity-force:  F_s = c·v_m                              (eq. 5)
//   coupling:        F_s = K_f·(X_m − X_s) + B_f·(Ẋ_m − Ẋ_s)   (seed 001, eqs. 1–2 corrected)
// The device renders −F_m on the handle: F_m = F_s + F_e (eq. 2) for the force mappings; F_m = F_s for the
// coupling, whose spring already carries the environment's force back (adding F_e would count it twice).
#include <optional>
#include <string>

#include "common/config/schema.hpp"
#include "common/model/seed_values.hpp"
#include "common/types.hpp"
#include "protocol/messages.hpp"

namespace forcelink::master {

/// Where a Cartesian handle's workspace sits in the slave's frame, for the coupling of a Falcon to the 3-DOF
/// arm's tip: the handle at p [m] asks for the slave at x_d = origin + scale·R·p (ẋ_d = scale·R·ṗ), with R
/// the signed permutation `axes` names; the force rendered on the handle is Rᵀ·F, not scaled (the operator
/// feels the newtons the slave's spring pulls with). The identity by default, and only for the coupling.
struct HandleWorkspace {
  Vec3 origin_m = Vec3::Zero();  ///< [m] the slave point of the handle's centre
  double scale = 1.0;            ///< slave metres per handle metre
  std::string axes = "x,y,z";    ///< slave x, y, z = these handle axes, each with an optional '-'

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.vec3("origin_m", origin_m, between(-100, 100), "the slave point the handle's centre maps to [m]");
    v.number("scale", scale, positive(1e3), "slave metres per handle metre");
    v.text("axes", axes, "slave x, y, z as handle axes, e.g. \"-z,-x,y\" (a signed permutation)");
    v.require(parse_axes(axes) ? "" : "must name x, y and z once each, as in \"-z,-x,y\"", "axes");
  }
  /// R, or empty when `text` is not a signed permutation of x, y, z.
  static std::optional<Eigen::Matrix3d> parse_axes(const std::string& text);
  [[nodiscard]] Eigen::Matrix3d rotation() const {
    return parse_axes(axes).value_or(Eigen::Matrix3d::Identity());
  }
};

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
  HandleWorkspace workspace;  ///< coupling only: the handle's place in the slave's frame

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
    v.section("workspace", workspace,
              "coupling of a Cartesian handle: where its workspace sits in the slave's frame");
  }
};

class Mapping {
 public:
  explicit Mapping(const MappingConfig& c);

  /// The slave-frame point and rate the handle at (p, v) asks for: x_d = origin + scale·R·p for the
  /// coupling, (p, v) itself for the force mappings.
  [[nodiscard]] Vec3 to_slave(const Vec3& p) const noexcept;
  [[nodiscard]] Vec3 rate_to_slave(const Vec3& v) const noexcept;
  /// The handle position whose x_d is x (what an operator who knows the mapping aims the handle at).
  [[nodiscard]] Vec3 from_slave(const Vec3& x) const noexcept;

  /// F_s for the handle's position p and velocity v, given the slave's last reported state.
  [[nodiscard]] Vec3 demand(const Vec3& p, const Vec3& v, const protocol::EnvFeedback& fb) const noexcept;
  /// F_m: what the operator must hold against (the device renders −F_m).
  [[nodiscard]] Vec3 operator_force(const Vec3& demand, const protocol::EnvFeedback& fb) const noexcept;
  [[nodiscard]] MappingKind kind() const noexcept { return kind_; }
  [[nodiscard]] const MappingConfig& config() const noexcept { return c_; }

 private:
  MappingConfig c_;
  MappingKind kind_;
  Eigen::Matrix3d rotation_;  // R of the workspace (identity but for the coupling)
  Vec3 origin_;
  double scale_;
};

}  // namespace forcelink::master
