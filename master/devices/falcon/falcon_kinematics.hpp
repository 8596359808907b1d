#pragma once
// The Novint Falcon's parallel mechanism (docs/DEVICES.md, "Kinematics"): three legs at angles φ_i around
// the handle's axis, each an arm of length a driven by a motor (the joint angle θ1) and a parallelogram shin
// of length b; the handle only translates (Stamper 1997, the geometry as libnifalcon documents it).
// Inverse kinematics is closed form; forward kinematics is Newton's method on it with the analytic Jacobian.
// Frame: origin at the mechanism's centre, z out of the device toward the user, metres and radians.
#include <array>
#include <optional>

#include <Eigen/Core>

#include "common/config/schema.hpp"
#include "common/types.hpp"

namespace forcelink::master::falcon {

using Joints = Eigen::Vector3d;  ///< θ1 of the three legs [rad]
using Mat3 = Eigen::Matrix3d;

struct FalconGeometry {
  double a_m = 0.060;          ///< arm (thigh) length
  double b_m = 0.1025;         ///< shin parallelogram length
  double c_m = 0.01443;        ///< shin joint → handle centre, u component
  double d_m = 0.01125;        ///< shin → handle joint length
  double e_m = 0.01125;        ///< knee → shin joint length
  double f_m = -0.025;         ///< shin joint → handle centre, v component
  double r_m = 0.040;          ///< frame origin → leg base, u component
  double s_m = -0.02309;       ///< frame origin → leg base, v component
  double leg_offset_deg = 15;  ///< the legs' common rotation from 90°, −30°, −150°
  double centre_z_m = 0.11;    ///< the workspace centre on the axis (handle positions are reported from it)

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("a_m", a_m, positive(1), "arm length a [m]");
    v.number("b_m", b_m, positive(1), "shin length b [m]");
    v.number("c_m", c_m, between(-1, 1), "shin joint to handle centre, u [m]");
    v.number("d_m", d_m, non_negative(1), "shin to handle joint d [m]");
    v.number("e_m", e_m, non_negative(1), "knee to shin joint e [m]");
    v.number("f_m", f_m, between(-1, 1), "shin joint to handle centre, v [m]");
    v.number("r_m", r_m, between(-1, 1), "origin to leg base, u [m]");
    v.number("s_m", s_m, between(-1, 1), "origin to leg base, v [m]");
    v.number("leg_offset_deg", leg_offset_deg, between(-180, 180), "legs' rotation offset [deg]");
    v.number("centre_z_m", centre_z_m, positive(1), "workspace centre on the axis [m]");
  }
};

class FalconKinematics {
 public:
  explicit FalconKinematics(const FalconGeometry& g = {});

  /// The joint angles that put the handle at p; empty outside the mechanism's reach.
  [[nodiscard]] std::optional<Joints> inverse(const Vec3& p) const;
  /// dθ/dp at p (rows: legs): the inverse Jacobian, analytic. Empty outside the reach.
  [[nodiscard]] std::optional<Mat3> inverse_jacobian(const Vec3& p) const;
  /// The handle position for joint angles θ, by Newton's method from `guess` (the last position: one or two
  /// iterations at 1 kHz), damped so that it stays inside the reach. Empty when it does not converge.
  [[nodiscard]] std::optional<Vec3> forward(const Joints& theta, const Vec3& guess) const;
  /// Joint torques [N·m] that render force F [N] at p: τ = Jᵀ·F with J = dp/dθ. Empty outside the reach or
  /// at a singular pose.
  [[nodiscard]] std::optional<Joints> torques_for(const Vec3& p, const Vec3& force) const;
  /// The force [N] at the handle that joint torques τ balance (statics: F = J⁻ᵀ·τ).
  [[nodiscard]] std::optional<Vec3> force_from(const Vec3& p, const Joints& tau) const;

  [[nodiscard]] Vec3 centre() const { return {0.0, 0.0, g_.centre_z_m}; }
  [[nodiscard]] const FalconGeometry& geometry() const { return g_; }

 private:
  struct Leg {
    double theta1, theta3, x, y;  // the arm angle and the intermediate quantities its derivatives need
  };
  [[nodiscard]] std::optional<Leg> solve_leg(const Vec3& p, int i) const;

  FalconGeometry g_;
  std::array<double, 3> phi_{};
};

}  // namespace forcelink::master::falcon
