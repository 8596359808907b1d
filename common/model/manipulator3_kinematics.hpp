#pragma once
// Seed 001's 3-DOF manipulator (section 4, Fig. 4): a revolute base (θ1, about the vertical z0), a revolute
// shoulder (θ2) offset sideways by l2, and a prismatic reach (d3) — the positioning joints of Fu et al.'s
// Stanford arm, whose inverse kinematics the seed's eqs. 9–11 are (docs/MODELS.md, "3-DOF manipulator",
// for the derivation and every difference from the printed equations). Standard Denavit–Hartenberg form,
// A_i = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i):
//
//   i   θ_i    d_i    a_i   α_i
//   1   θ1     d1     0     −90°
//   2   θ2     l2     0     +90°
//   3   0      d3     0     0
//
// Joints are a Vec3 (θ1 [rad], θ2 [rad], d3 [m]); positions are in the base frame [m].
#include <Eigen/Dense>
#include <cmath>
#include <optional>
#include <string>

#include "common/config/schema.hpp"
#include "common/types.hpp"

namespace forcelink {

struct Manipulator3Geometry {
  double base_height_m = 0.10;      ///< d1: the shoulder's height above the base frame
  double shoulder_offset_m = 0.05;  ///< l2 (the seed's l_2, Fu's d2): the shoulder's sideways offset
  double yaw_min_rad = -2.6, yaw_max_rad = 2.6;     ///< θ1's travel
  double pitch_min_rad = 0.3, pitch_max_rad = 2.8;  ///< θ2's travel, from the vertical (keeps off S2 = 0)
  double reach_min_m = 0.10, reach_max_m = 0.40;    ///< d3's travel (keeps off d3 = 0)

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("base_height_m", base_height_m, between(-10, 10), "d1: shoulder height [m]");
    v.number("shoulder_offset_m", shoulder_offset_m, between(-10, 10), "l2: shoulder's sideways offset [m]");
    v.number("yaw_min_rad", yaw_min_rad, between(-6.3, 6.3), "theta1's lower limit [rad]");
    v.number("yaw_max_rad", yaw_max_rad, between(-6.3, 6.3), "theta1's upper limit [rad]");
    v.require(yaw_min_rad < yaw_max_rad ? "" : "must be above yaw_min_rad", "yaw_max_rad");
    v.number("pitch_min_rad", pitch_min_rad, between(-6.3, 6.3),
             "theta2's lower limit, from the vertical [rad]");
    v.number("pitch_max_rad", pitch_max_rad, between(-6.3, 6.3), "theta2's upper limit [rad]");
    v.require(pitch_min_rad < pitch_max_rad ? "" : "must be above pitch_min_rad", "pitch_max_rad");
    v.number("reach_min_m", reach_min_m, positive(10), "d3's lower limit [m]");
    v.number("reach_max_m", reach_max_m, positive(10), "d3's upper limit [m]");
    v.require(reach_min_m < reach_max_m ? "" : "must be above reach_min_m", "reach_max_m");
  }
};

/// Which of the two arm postures eq. 9's ± picks: the shoulder's reach ρ = C1·px + S1·py positive or
/// negative.
enum class ArmBranch { kPositive, kNegative };

class Manipulator3Kinematics {
 public:
  explicit Manipulator3Kinematics(const Manipulator3Geometry& g = {}) : g_(g) {}

  /// ^{i−1}A_i for joint i = 1, 2, 3 at joints q.
  [[nodiscard]] Eigen::Matrix4d link_transform(int i, const Vec3& q) const {
    const double dh[3][4] = {
        {q[0], g_.base_height_m, 0, -M_PI / 2}, {q[1], g_.shoulder_offset_m, 0, M_PI / 2}, {0, q[2], 0, 0}};
    const auto& [theta, d, a, alpha] = dh[i - 1];
    const double ct = std::cos(theta), st = std::sin(theta), ca = std::cos(alpha), sa = std::sin(alpha);
    Eigen::Matrix4d A;
    A << ct, -st * ca, st * sa, a * ct,  //
        st, ct * ca, -ct * sa, a * st,   //
        0, sa, ca, d,                    //
        0, 0, 0, 1;
    return A;
  }
  /// ^0T_3 = A1·A2·A3 (eq. 8, corrected).
  [[nodiscard]] Eigen::Matrix4d transform(const Vec3& q) const {
    return link_transform(1, q) * link_transform(2, q) * link_transform(3, q);
  }

  /// The point of link 3 at distance s from the shoulder along its axis (the tip: s = d3), closed form.
  [[nodiscard]] Vec3 point(const Vec3& q, double s) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double l2 = g_.shoulder_offset_m;
    return {c1 * s2 * s - s1 * l2, s1 * s2 * s + c1 * l2, c2 * s + g_.base_height_m};
  }
  [[nodiscard]] Vec3 tip(const Vec3& q) const { return point(q, q[2]); }
  /// The shoulder (joint 2's origin, where link 3 starts).
  [[nodiscard]] Vec3 shoulder(const Vec3& q) const { return point(q, 0.0); }

  /// ∂point/∂q of the point of link 3 at distance s from the shoulder: that point rides on link 3, so it
  /// moves with d3 along the link's axis (the third column) wherever it is.
  [[nodiscard]] Eigen::Matrix3d jacobian(const Vec3& q, double s) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double l2 = g_.shoulder_offset_m;
    Eigen::Matrix3d J;
    J << -s1 * s2 * s - c1 * l2, c1 * c2 * s, c1 * s2,  //
        c1 * s2 * s - s1 * l2, s1 * c2 * s, s1 * s2,    //
        0, -s2 * s, c2;
    return J;
  }
  [[nodiscard]] Eigen::Matrix3d jacobian(const Vec3& q) const { return jacobian(q, q[2]); }

  /// J̇·q̇ of the point at distance s (the acceleration of the point when q̈ = 0): the velocity-product term
  /// of the dynamics.
  [[nodiscard]] Vec3 bias_acceleration(const Vec3& q, const Vec3& qd, double s) const {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    const double l2 = g_.shoulder_offset_m, w1 = qd[0], w2 = qd[1], v3 = qd[2];
    // In the arm's vertical plane: u = S2·s (the reach from the z0 axis), w = C2·s (the height).
    const double u = s2 * s, du = c2 * s * w2 + s2 * v3;
    const double ddu = -s2 * s * w2 * w2 + 2 * c2 * w2 * v3;
    const double ddw = -c2 * s * w2 * w2 - 2 * s2 * w2 * v3;
    return {-c1 * w1 * w1 * u - 2 * s1 * w1 * du + c1 * ddu + s1 * l2 * w1 * w1,
            -s1 * w1 * w1 * u + 2 * c1 * w1 * du + s1 * ddu - c1 * l2 * w1 * w1, ddw};
  }

  /// |det J| = |S2|·d3²: zero where the reach points along z0 (θ2 = 0, π) or is zero (d3 = 0).
  [[nodiscard]] double manipulability(const Vec3& q) const { return std::abs(std::sin(q[1])) * q[2] * q[2]; }

  /// Eqs. 9–11, corrected: the joints that put the tip at p on the given branch, or nothing (and `why`)
  /// when p is inside the offset's cylinder (r < |l2|) or on the shoulder's axis (d3 = 0).
  [[nodiscard]] std::optional<Vec3> inverse(const Vec3& p, ArmBranch branch,
                                            std::string* why = nullptr) const {
    const double l2 = g_.shoulder_offset_m, r2 = p.x() * p.x() + p.y() * p.y(), h = p.z() - g_.base_height_m;
    if (r2 < l2 * l2) {
      if (why) *why = "the point is within the shoulder offset's cylinder (r < l2): out of reach";
      return std::nullopt;
    }
    const double rho = (branch == ArmBranch::kPositive ? 1 : -1) * std::sqrt(r2 - l2 * l2);
    const double theta1 = std::atan2(p.y(), p.x()) - std::atan2(l2, rho);  // eq. 9
    const double reach = std::hypot(rho, h);
    if (!(reach > 1e-12)) {
      if (why) *why = "the point is on the shoulder's axis (d3 = 0): theta2 is undefined";
      return std::nullopt;
    }
    const double theta2 = std::atan2(rho, h);  // eq. 11 (the seed's θ3)
    return Vec3(std::remainder(theta1, 2 * M_PI), theta2, reach);
  }

  /// The joint-limit problem of q, or empty.
  [[nodiscard]] std::string limit_problem(const Vec3& q) const {
    if (q[0] < g_.yaw_min_rad || q[0] > g_.yaw_max_rad) return "theta1 beyond its travel";
    if (q[1] < g_.pitch_min_rad || q[1] > g_.pitch_max_rad) return "theta2 beyond its travel";
    if (q[2] < g_.reach_min_m || q[2] > g_.reach_max_m) return "d3 beyond its travel";
    return "";
  }

  [[nodiscard]] const Manipulator3Geometry& geometry() const { return g_; }

 private:
  Manipulator3Geometry g_;
};

}  // namespace forcelink
