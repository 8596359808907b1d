#include "tests/falcon_sim/delta_linkage.hpp"

#include <cmath>
#include <numbers>

namespace forcelink::falcon_sim {

DeltaLinkage::DeltaLinkage(LinkageDimensions dims) : d_(dims) {
  // Legs at 90°, −30° and −150° about the axis (top, then clockwise seen from the front), all turned by
  // the offset: libnifalcon's phy[].
  constexpr double kPi = std::numbers::pi;
  leg_azimuth_ = {kPi / 2 + d_.leg_offset_rad, -kPi / 6 + d_.leg_offset_rad, -5 * kPi / 6 + d_.leg_offset_rad};
}

std::optional<double> DeltaLinkage::leg_angle(int leg, const Vec3& p) const {
  // Leg frame: rotate the handle's position by the leg's azimuth and move the origin to the leg's base.
  const double ca = std::cos(leg_azimuth_[leg]), sa = std::sin(leg_azimuth_[leg]);
  const double u = ca * p.x() + sa * p.y() - d_.base_u_m;
  const double v = -sa * p.x() + ca * p.y() - d_.base_v_m;
  const double w = p.z();
  // The shin joint nearest the handle, seen from the motor axis: (q_u, q_v, q_w).
  const double q_u = u + d_.handle_u_m, q_v = v + d_.handle_v_m, q_w = w;
  // The parallelogram keeps that joint on a torus about the knee: its side b swings out of the arm's plane
  // by q_v, so in the plane the joint sits (d + e + √(b² − q_v²)) from the knee.
  const double out_of_plane = d_.shin_m * d_.shin_m - q_v * q_v;
  if (out_of_plane < 0) return std::nullopt;
  const double reach = d_.handle_joint_m + d_.knee_joint_m + std::sqrt(out_of_plane);
  // The knee (a cos θ, a sin θ) lies on that circle about (q_u, q_w): θ by the triangle motor axis – knee –
  // joint, the law of cosines at the motor axis.
  const double dist = std::hypot(q_u, q_w);
  const double cos_at_axis = (d_.arm_m * d_.arm_m + dist * dist - reach * reach) / (2 * d_.arm_m * dist);
  if (!(std::abs(cos_at_axis) <= 1.0)) return std::nullopt;
  // Of the two knees the assembled one is the one turned away from the handle's side (toward −w first).
  return std::atan2(q_w, q_u) - std::acos(cos_at_axis);
}

std::optional<JointAngles> DeltaLinkage::arm_angles(const Vec3& p) const {
  JointAngles theta{};
  for (int leg = 0; leg < 3; ++leg) {
    const auto t = leg_angle(leg, p);
    if (!t) return std::nullopt;
    theta[leg] = *t;
  }
  return theta;
}

std::optional<Vec3> DeltaLinkage::handle_force(const Vec3& p, const JointTorques& tau) const {
  constexpr double kStep = 1e-7;  // [m]: the central difference's error ~ h² θ''' ≈ 10⁻¹¹ relative
  Vec3 force = Vec3::Zero();
  for (int j = 0; j < 3; ++j) {
    Vec3 h = Vec3::Zero();
    h[j] = kStep;
    const auto ahead = arm_angles(p + h), behind = arm_angles(p - h);
    if (!ahead || !behind) return std::nullopt;
    for (int i = 0; i < 3; ++i) force[j] += tau[i] * ((*ahead)[i] - (*behind)[i]) / (2 * kStep);
  }
  return force;
}

}  // namespace forcelink::falcon_sim
