#pragma once
// Seed 001's 3-DOF manipulator as a body (docs/MODELS.md, "3-DOF manipulator"): its joint-space dynamics,
// joint stops, and an unknown environment of obstacles that link 3 and the tip can hit. Masses: a rotor and
// link inertia I1 on the base joint, the shoulder's mass m2 at the shoulder (l2 from the base axis) with a
// symmetric inertia I2 about it, and the tool's mass m3 at the tip. Kinetic energy
//   T = ½·(I1 + m2·l2² + I2)·θ̇1² + ½·I2·θ̇2² + ½·m3·|ṗ|²,   ṗ = J(q)·q̇
// so M(q) = D + m3·JᵀJ with D = diag(I1 + m2·l2² + I2, I2, 0), and the equations of motion
//   M(q)·q̈ + m3·Jᵀ·(J̇·q̇) + B·q̇ = τ + Jᵀ·m3·g + Σ J_cᵀ·F_c + τ_stops
// (the point mass's Lagrange equations, exact: the velocity terms are m3·Jᵀ·J̇q̇).
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/config/schema.hpp"
#include "common/model/contact_substep.hpp"
#include "common/model/manipulator3_kinematics.hpp"
#include "common/model/substep_rule.hpp"

namespace forcelink {

enum class ObstacleShape { kSphere, kPlane, kBox };
inline constexpr config::Name<ObstacleShape> kObstacleShapeNames[] = {
    {"sphere", ObstacleShape::kSphere}, {"plane", ObstacleShape::kPlane}, {"box", ObstacleShape::kBox}};

/// A rigid or compliant obstacle the operator does not know of: a penalty spring-damper on whatever of
/// link 3 enters it, F = max(0, k·δ − c·v_n)·n along its outward normal n.
struct Obstacle {
  std::string name = "obstacle";
  ObstacleShape shape = ObstacleShape::kPlane;
  Vec3 centre = Vec3(0.35, 0, 0);           ///< [m] sphere's centre, a point of the plane, box's centre
  Vec3 normal = Vec3(-1, 0, 0);             ///< the plane's outward normal (the solid is behind it)
  double radius_m = 0.05;                   ///< sphere
  Vec3 half_size = Vec3(0.05, 0.05, 0.05);  ///< [m] box
  double stiffness_npm = 2000.0;            ///< k [N/m]: 2000 is firm to the hand (a rubber block)
  double damping_nspm = 10.0;               ///< c [N·s/m]

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("name", name, "what the collision reports");
    choose(v, "shape", shape, kObstacleShapeNames, "sphere, plane or box");
    v.vec3("centre", centre, between(-100, 100),
           "sphere's centre, a point of the plane, or box's centre [m]");
    v.vec3("normal", normal, between(-1e3, 1e3), "the plane's outward normal (the solid is behind it)");
    v.require(normal.norm() > 1e-9 ? "" : "must not be zero", "normal");
    v.number("radius_m", radius_m, positive(100), "sphere's radius [m]");
    v.vec3("half_size", half_size, between(0, 100), "box's half sizes along x, y, z [m]");
    v.number("stiffness_npm", stiffness_npm, positive(1e7), "contact stiffness k [N/m]");
    v.number("damping_nspm", damping_nspm, non_negative(1e5), "contact damping c [N*s/m]");
  }

  /// Depth δ ≥ 0 of point p inside, and the outward normal there; false when p is outside.
  [[nodiscard]] bool penetration(const Vec3& p, double& depth, Vec3& n) const {
    depth = signed_depth(p, n);
    return depth > 0;
  }

  /// δ of point p, > 0 inside and ≤ 0 outside, continuous across the surface, and the outward normal there
  /// (a box's outside: the face of the axis p is furthest out on). The gap that locates a crossing.
  [[nodiscard]] double signed_depth(const Vec3& p, Vec3& n) const {
    switch (shape) {
      case ObstacleShape::kSphere: {
        const Vec3 r = p - centre;
        const double d = r.norm();
        n = d > 1e-12 ? Vec3(r / d) : Vec3(0, 0, 1);
        return radius_m - d;
      }
      case ObstacleShape::kPlane:
        n = normal.normalized();
        return -(p - centre).dot(n);
      case ObstacleShape::kBox: {
        const Vec3 r = p - centre;
        double depth = std::numeric_limits<double>::infinity();
        for (int i = 0; i < 3; ++i) {
          const double inside = half_size[i] - std::abs(r[i]);
          if (inside < depth) {
            depth = inside;
            n = Vec3::Zero();
            n[i] = r[i] >= 0 ? 1 : -1;  // out through the nearest face
          }
        }
        return depth;
      }
    }
    n = Vec3(0, 0, 1);
    return -std::numeric_limits<double>::infinity();
  }
};

struct Manipulator3Params {
  Manipulator3Geometry geometry;
  double base_inertia_kgm2 = 0.02;      ///< I1: the base joint's rotor and link 1 [kg·m²]
  double shoulder_mass_kg = 1.0;        ///< m2, at the shoulder [kg]
  double shoulder_inertia_kgm2 = 0.01;  ///< I2: the shoulder's rotor and link 2, about the shoulder [kg·m²]
  double tool_mass_kg = 0.5;            ///< m3, at the tip: link 3 and its tool [kg]
  Vec3 friction = Vec3(0.05, 0.05, 2.0);            ///< B: viscous, [N·m·s/rad, N·m·s/rad, N·s/m]
  bool gravity = false;                             ///< the seed's prototype lies flat; true: g along −z0
  double stop_stiffness = 200.0;                    ///< joint stops [N·m/rad] (and N/m for d3)
  double stop_damping = 2.0;                        ///< [N·m·s/rad] (N·s/m)
  Vec3 initial_joints = Vec3(0.0, M_PI / 2, 0.25);  ///< θ1 [rad], θ2 [rad], d3 [m]
  std::vector<Obstacle> obstacles;
  double max_substep_s = 1e-4;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.section("geometry", geometry, "Denavit-Hartenberg dimensions and joint travel");
    v.number("base_inertia_kgm2", base_inertia_kgm2, positive(1e3),
             "I1: base joint's rotor and link 1 [kg*m^2]");
    v.number("shoulder_mass_kg", shoulder_mass_kg, non_negative(1e3), "m2 at the shoulder [kg]");
    v.number("shoulder_inertia_kgm2", shoulder_inertia_kgm2, positive(1e3),
             "I2: shoulder's rotor and link 2 [kg*m^2]");
    v.number("tool_mass_kg", tool_mass_kg, positive(1e3), "m3 at the tip [kg]");
    v.vec3("friction", friction, non_negative(1e4),
           "viscous friction per joint [N*m*s/rad, N*m*s/rad, N*s/m]");
    v.flag("gravity", gravity, "gravity along -z0 (the seed's prototype lies flat: off)");
    v.number("stop_stiffness", stop_stiffness, non_negative(1e6), "joint stops' stiffness [N*m/rad, N/m]");
    v.number("stop_damping", stop_damping, non_negative(1e4), "joint stops' damping");
    v.vec3("initial_joints", initial_joints, between(-10, 10),
           "theta1 [rad], theta2 [rad], d3 [m] at the start");
    v.list("obstacles", obstacles, 0, "the unknown environment");
    v.number("max_substep_s", max_substep_s, between(kMinSubstepS, 0.01), "largest integration substep [s]");
  }
};

/// One contact: which obstacle, where, how deep, and the force on the arm.
struct Manipulator3Contact {
  int obstacle = -1;  ///< index in the config's list; −1: none
  Vec3 point = Vec3::Zero();
  Vec3 force = Vec3::Zero();  ///< [N] on the arm (the obstacle pushes it out)
  double depth = 0.0;
};

class Manipulator3 {
 public:
  static constexpr int kLinkPoints = 8;  ///< points of link 3 tested against the obstacles, the tip included

  explicit Manipulator3(const Manipulator3Params& p)
      : p_(p),
        kin_(p.geometry),
        q_(p.initial_joints),
        at_start_(kLinkPoints * p.obstacles.size()),
        at_end_(at_start_.size()) {
    d_ =
        Eigen::Vector3d(p.base_inertia_kgm2 + p.shoulder_mass_kg * std::pow(p.geometry.shoulder_offset_m, 2) +
                            p.shoulder_inertia_kgm2,
                        p.shoulder_inertia_kgm2, 0.0)
            .asDiagonal();
    h_limit_ = substep_rule(p, d_);
  }

  /// [s] the substep rule (common/model/substep_rule.hpp) on the stiffest and the most damped joint, each
  /// joint's stiffness over its own inertia in its own units (docs/MODELS.md, "3-DOF manipulator"): a stop
  /// [N·m/rad or N/m] over the configuration's least M_jj — D's (I1 + m2·l2² + I2, I2) [kg·m²] for the
  /// rotations, m3 [kg] for d3 — and the obstacles, a point at lever r adding k·r² to a joint whose M_jj has
  /// the tool's m3·r_tip² ≥ m3·r² in it: at most kLinkPoints·k/m3 [1/s²] on any joint, and c likewise.
  static double substep_rule(const Manipulator3Params& p, const Eigen::Matrix3d& d) noexcept {
    double k = 0, c = 0;
    for (const auto& o : p.obstacles) k = std::max(k, o.stiffness_npm), c = std::max(c, o.damping_nspm);
    const double contact_omega2 = kLinkPoints * k / p.tool_mass_kg;  // [1/s²]
    const double contact_rate = kLinkPoints * c / p.tool_mass_kg;    // [1/s]
    const Vec3 least_inertia(d(0, 0), d(1, 1), p.tool_mass_kg);      // [kg·m², kg·m², kg]
    double h = p.max_substep_s;
    for (int j = 0; j < 3; ++j)
      h = substep_limit_of_rates(p.stop_stiffness / least_inertia[j] + contact_omega2,
                                 (p.friction[j] + p.stop_damping) / least_inertia[j] + contact_rate, h);
    return h;
  }

  /// Advances by dt [s] under joint torques τ (θ1, θ2 [N·m], d3 [N]), held over dt.
  /// Each substep that changes which points of link 3 are inside which obstacle is split at the change
  /// (common/model/contact_substep.hpp, docs/MODELS.md "Contact changes").
  void step(const Vec3& tau, double dt) noexcept {
    const int n = substep_count(dt, h_limit_);
    const double h = dt / n;
    for (int i = 0; i < n; ++i) split_substep(tau, h);
    contact_torque(q_, qd_);  // the state's contacts, for the feedback
  }

  /// q̈ at (q, q̇) under τ, the contacts taken where the points are.
  [[nodiscard]] Vec3 acceleration(const Vec3& q, const Vec3& qd, const Vec3& tau) noexcept {
    return acceleration(q, qd, tau, nullptr);
  }

  /// q̈ at (q, q̇) under τ with the contacts of `inside` (null: where the points are).
  [[nodiscard]] Vec3 acceleration(const Vec3& q, const Vec3& qd, const Vec3& tau,
                                  const std::vector<char>* inside) noexcept {
    const Eigen::Matrix3d J = kin_.jacobian(q);
    const Eigen::Matrix3d M = d_ + p_.tool_mass_kg * J.transpose() * J;
    Vec3 rhs = tau - p_.friction.cwiseProduct(qd) -
               p_.tool_mass_kg * J.transpose() * kin_.bias_acceleration(q, qd, q[2]);
    if (p_.gravity) rhs += J.transpose() * Vec3(0, 0, -9.81 * p_.tool_mass_kg);
    rhs += contact_torque(q, qd, inside) + stop_torque(q, qd);
    return M.ldlt().solve(rhs);
  }

  [[nodiscard]] double kinetic_energy() const {
    const Eigen::Matrix3d J = kin_.jacobian(q_);
    return 0.5 * qd_.dot((d_ + p_.tool_mass_kg * J.transpose() * J) * qd_);
  }
  [[nodiscard]] const Vec3& joints() const { return q_; }
  [[nodiscard]] const Vec3& rates() const { return qd_; }
  /// Σ J_cᵀ·F_c of the last state: the generalised force the obstacles put on the arm.
  [[nodiscard]] const Vec3& contact_joint_force() const { return tau_c_; }
  /// Σ F_c of the last state [N]: the obstacles' net force on the arm, in the base frame.
  [[nodiscard]] const Vec3& contact_force() const { return f_c_; }
  /// The deepest contact of the last state (obstacle −1: none).
  [[nodiscard]] const Manipulator3Contact& contact() const { return deepest_; }
  [[nodiscard]] const Manipulator3Kinematics& kinematics() const { return kin_; }
  [[nodiscard]] const Manipulator3Params& params() const { return p_; }
  [[nodiscard]] double substep() const { return h_limit_; }
  void set_state(const Vec3& q, const Vec3& qd) { q_ = q, qd_ = qd; }

 private:
  struct Motion {
    Vec3 q, qd;
  };

  /// One substep of h [s]. Its contact set at the start, `at_start_`, and at the end of a substep under that
  /// set, `at_end_`: where they differ, the substep is split where the first of the pairs that change
  /// crosses — the gap is the least of their signed depths, each oriented to be > 0 before its change.
  void split_substep(const Vec3& tau, double h) noexcept {
    const auto piece = [&](Motion m, double step, bool before) {
      m.qd += step * acceleration(m.q, m.qd, tau, before ? &at_start_ : &at_end_);
      m.q += step * m.qd;
      return m;
    };
    const Motion start{q_, qd_};
    contact_set(q_, at_start_);
    const Motion whole = piece(start, h, true);
    contact_set(whole.q, at_end_);
    if (at_end_ == at_start_) {
      q_ = whole.q, qd_ = whole.qd;
      return;
    }
    const auto gap = [&](const Motion& m) {
      double least = std::numeric_limits<double>::infinity();
      for_each_pair(m.q, [&](std::size_t pair, const Vec3& point, const Obstacle& ob, double) {
        if (at_start_[pair] == at_end_[pair]) return;
        Vec3 n;
        const double depth = ob.signed_depth(point, n);
        least = std::min(least, at_start_[pair] ? depth : -depth);
      });
      return -least;  // < 0 on the start's side (contact_substep's "inside" is the start set's law)
    };
    const Motion m = contact_substep(start, h, piece, gap);
    q_ = m.q, qd_ = m.qd;
  }

  /// f(pair index, point, obstacle, s) for each of link 3's points and each obstacle, at q.
  template <class F>
  void for_each_pair(const Vec3& q, const F& f) const {
    for (int k = 1; k <= kLinkPoints; ++k) {
      const double s = q[2] * k / kLinkPoints;  // from the shoulder's side to the tip
      const Vec3 point = kin_.point(q, s);
      for (std::size_t o = 0; o < p_.obstacles.size(); ++o)
        f((k - 1) * p_.obstacles.size() + o, point, p_.obstacles[o], s);
    }
  }

  /// Which pairs have their point inside their obstacle at q.
  void contact_set(const Vec3& q, std::vector<char>& inside) const noexcept {
    for_each_pair(q, [&](std::size_t pair, const Vec3& point, const Obstacle& ob, double) {
      Vec3 n;
      inside[pair] = ob.signed_depth(point, n) > 0;
    });
  }

  /// Σ J_cᵀ·F_c over link 3's points inside obstacles — or, with `inside`, over that set's pairs, the law
  /// continued past the surface (its clamp at 0 as inside) — and remembers the deepest contact.
  Vec3 contact_torque(const Vec3& q, const Vec3& qd, const std::vector<char>* inside = nullptr) noexcept {
    tau_c_.setZero();
    f_c_.setZero();
    deepest_ = {};
    for_each_pair(q, [&](std::size_t pair, const Vec3& point, const Obstacle& ob, double s) {
      Vec3 n;
      const double depth = ob.signed_depth(point, n);
      if (inside ? !(*inside)[pair] : depth <= 0) return;
      const Eigen::Matrix3d Jc = kin_.jacobian(q, s);
      const double vn = (Jc * qd).dot(n);  // the point's speed out of the obstacle
      const Vec3 f = std::max(0.0, ob.stiffness_npm * depth - ob.damping_nspm * vn) * n;
      tau_c_ += Jc.transpose() * f;
      f_c_ += f;
      if (depth > deepest_.depth) deepest_ = {static_cast<int>(pair % p_.obstacles.size()), point, f, depth};
    });
    return tau_c_;
  }

  /// One-sided spring-dampers past each joint's travel, pushing back only.
  [[nodiscard]] Vec3 stop_torque(const Vec3& q, const Vec3& qd) const noexcept {
    const auto& g = p_.geometry;
    const double lo[3] = {g.yaw_min_rad, g.pitch_min_rad, g.reach_min_m};
    const double hi[3] = {g.yaw_max_rad, g.pitch_max_rad, g.reach_max_m};
    Vec3 t = Vec3::Zero();
    for (int j = 0; j < 3; ++j) {
      if (q[j] > hi[j]) t[j] = std::min(0.0, -p_.stop_stiffness * (q[j] - hi[j]) - p_.stop_damping * qd[j]);
      if (q[j] < lo[j]) t[j] = std::max(0.0, p_.stop_stiffness * (lo[j] - q[j]) - p_.stop_damping * qd[j]);
    }
    return t;
  }

  Manipulator3Params p_;
  Manipulator3Kinematics kin_;
  Eigen::Matrix3d d_;
  double h_limit_ = 1e-4;
  Vec3 q_, qd_ = Vec3::Zero(), tau_c_ = Vec3::Zero(), f_c_ = Vec3::Zero();
  Manipulator3Contact deepest_;
  std::vector<char> at_start_, at_end_;  // contact sets of a substep (allocated once: step() is real-time)
};

}  // namespace forcelink
