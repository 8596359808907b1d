#include "master/devices/falcon/falcon_kinematics.hpp"

#include <cmath>
#include <numbers>

#include <Eigen/LU>

namespace forcelink::master::falcon {

namespace {
constexpr double kPi = std::numbers::pi;

/// The leg frame's rotation: u, v in the leg's plane, w along the axis.
Mat3 leg_rotation(double phi) {
  Mat3 r;
  r << std::cos(phi), std::sin(phi), 0, -std::sin(phi), std::cos(phi), 0, 0, 0, 1;
  return r;
}

/// A matrix whose determinant is this small is singular for the mechanism (its Jacobian entries are O(10)).
constexpr double kSingularDeterminant = 1e-9;
}  // namespace

FalconKinematics::FalconKinematics(const FalconGeometry& g) : g_(g) {
  const double offset = g.leg_offset_deg * kPi / 180.0;
  phi_ = {kPi / 2 + offset, -kPi / 6 + offset, -5 * kPi / 6 + offset};
}

// One leg in its own frame (u, v, w) = R(φ)·p − (r, s, 0):
//   v = b·cos θ3 − f,   u + c = a·cos θ1 + L·cos θ2,   w = a·sin θ1 + L·sin θ2,   L = d + e + b·sin θ3.
// θ3 follows from v; θ1 is where a circle of radius a about the leg's base meets one of radius L about
// (u + c, w); the mechanism's assembly is the branch θ1 = β − α.
std::optional<FalconKinematics::Leg> FalconKinematics::solve_leg(const Vec3& p, int i) const {
  const Vec3 q = leg_rotation(phi_[i]) * p - Vec3(g_.r_m, g_.s_m, 0.0);
  const double cos3 = (q.y() + g_.f_m) / g_.b_m;
  if (!(std::abs(cos3) < 1.0)) return std::nullopt;
  const double theta3 = std::acos(cos3);
  const double l = g_.d_m + g_.e_m + g_.b_m * std::sin(theta3);
  const double x = q.x() + g_.c_m, y = q.z();
  const double rho = std::hypot(x, y);
  const double cos_alpha = (g_.a_m * g_.a_m + rho * rho - l * l) / (2 * g_.a_m * rho);
  if (!(std::abs(cos_alpha) < 1.0)) return std::nullopt;
  return Leg{std::atan2(y, x) - std::acos(cos_alpha), theta3, x, y};
}

std::optional<Joints> FalconKinematics::inverse(const Vec3& p) const {
  Joints theta;
  for (int i = 0; i < 3; ++i) {
    const auto leg = solve_leg(p, i);
    if (!leg) return std::nullopt;
    theta[i] = leg->theta1;
  }
  return theta;
}

// Implicit differentiation of G = (x − a·cos θ1)² + (y − a·sin θ1)² − L² = 0 with x = u + c, y = w and
// dL/dv = −cot θ3: dθ1/d(u, v, w) = −(G_x, G_L·dL/dv, G_y) / G_θ1, then through the leg's rotation.
std::optional<Mat3> FalconKinematics::inverse_jacobian(const Vec3& p) const {
  Mat3 jinv;
  for (int i = 0; i < 3; ++i) {
    const auto leg = solve_leg(p, i);
    if (!leg) return std::nullopt;
    const double c1 = std::cos(leg->theta1), s1 = std::sin(leg->theta1);
    const double l = g_.d_m + g_.e_m + g_.b_m * std::sin(leg->theta3);
    const double g_theta = 2 * g_.a_m * (leg->x * s1 - leg->y * c1);
    if (std::abs(g_theta) < 1e-12) return std::nullopt;
    const double g_x = 2 * (leg->x - g_.a_m * c1), g_y = 2 * (leg->y - g_.a_m * s1);
    const double g_v = -2 * l * (-std::cos(leg->theta3) / std::sin(leg->theta3));
    const Eigen::RowVector3d local(-g_x / g_theta, -g_v / g_theta, -g_y / g_theta);
    jinv.row(i) = local * leg_rotation(phi_[i]);
  }
  return jinv;
}

std::optional<Vec3> FalconKinematics::forward(const Joints& theta, const Vec3& guess) const {
  Vec3 p = guess;
  if (!inverse(p)) p = centre();  // a guess outside the reach: start from the centre
  for (int k = 0; k < 30; ++k) {
    const auto now = inverse(p);
    const auto jinv = inverse_jacobian(p);
    if (!now || !jinv || std::abs(jinv->determinant()) < kSingularDeterminant) return std::nullopt;
    Vec3 step = jinv->partialPivLu().solve(theta - *now);
    // Damped: a full Newton step from far away can leave the reach; halve it until it lands inside.
    for (int halvings = 0; halvings < 20 && !inverse(p + step); ++halvings) step *= 0.5;
    p += step;
    if (step.norm() < 1e-10) return p;
  }
  return std::nullopt;
}

std::optional<Joints> FalconKinematics::torques_for(const Vec3& p, const Vec3& force) const {
  const auto jinv = inverse_jacobian(p);
  if (!jinv || std::abs(jinv->determinant()) < kSingularDeterminant) return std::nullopt;
  // τ = Jᵀ·F with J = (dθ/dp)⁻¹: solve (dθ/dp)ᵀ·τ = F.
  return Joints(jinv->transpose().partialPivLu().solve(force));
}

std::optional<Vec3> FalconKinematics::force_from(const Vec3& p, const Joints& tau) const {
  const auto jinv = inverse_jacobian(p);
  if (!jinv) return std::nullopt;
  return Vec3(jinv->transpose() * tau);
}

}  // namespace forcelink::master::falcon
