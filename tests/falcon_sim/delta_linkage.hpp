#pragma once
// The Falcon's mechanism as the twin models it (docs/DEVICES.md, "The simulated Falcon"): three legs of a
// translational delta linkage (R. E. Stamper's parallel manipulator), each an arm driven by its motor and a
// parallelogram shin, with the dimensions libnifalcon publishes (FalconGeometry.h, measured by K. Ouellet).
// The hand holds the handle, so the twin needs the motor angles of a handle position and the force that
// motor torques put on the handle; it gets both from one relation per leg, the shin's torus (below), and
// takes the statics by virtual work over that relation, numerically: nothing here is the driver's.
#include <array>
#include <optional>

#include "common/types.hpp"

namespace forcelink::falcon_sim {

/// libnifalcon's FalconGeometry.h, renamed by what each length is [m, rad].
struct LinkageDimensions {
  double arm_m = 0.060;                 ///< [m] a: motor axis → knee
  double shin_m = 0.1025;               ///< [m] b: the parallelogram's long side
  double handle_u_m = 0.01443;          ///< [m] c: shin's handle joint → handle centre, along u
  double handle_joint_m = 0.01125;      ///< [m] d: shin → handle joint
  double knee_joint_m = 0.01125;        ///< [m] e: knee → shin joint
  double handle_v_m = -0.025;           ///< [m] f: shin's handle joint → handle centre, along v
  double base_u_m = 0.0400;             ///< [m] r: mechanism centre → leg base, along u
  double base_v_m = -0.02309;           ///< [m] s: mechanism centre → leg base, along v
  double leg_offset_rad = 0.2617993878; ///< [rad] the legs' common rotation about the axis (15°)
};

using JointAngles = std::array<double, 3>;  ///< [rad] each arm's angle θ1 about its motor axis
using JointTorques = std::array<double, 3>; ///< [N·m] each motor's torque on its arm

class DeltaLinkage {
 public:
  explicit DeltaLinkage(LinkageDimensions dims = {});

  /// The arm angles that put the handle at p [m, mechanism frame], or nothing when p is out of reach.
  [[nodiscard]] std::optional<JointAngles> arm_angles(const Vec3& p) const;
  /// The force [N] on the handle at p when the motors apply τ: by virtual work, F·δp = τ·δθ, so
  /// F_j = Σ_i τ_i ∂θ_i/∂p_j, each derivative a central difference. Nothing when p is at the reach's edge.
  [[nodiscard]] std::optional<Vec3> handle_force(const Vec3& p, const JointTorques& tau) const;

 private:
  [[nodiscard]] std::optional<double> leg_angle(int leg, const Vec3& p) const;

  LinkageDimensions d_;
  std::array<double, 3> leg_azimuth_;  // [rad] each leg's rotation about the axis
};

}  // namespace forcelink::falcon_sim
