#pragma once
// Seed 001's 3-DOF master arm, identical to the slave's (device.kind: manipulator3; docs/MODELS.md): a
// simulated manipulator (common/model/manipulator3.hpp, without obstacles) held at its tip by a scripted
// hand that reaches a sequence of targets. The device reads and renders in joint space — θ1, θ2 [rad, N·m],
// d3 [m, N] in x, y, z — so the coupling mapping is joint-space position-position, joint by joint, as the
// 1-DOF prototype's. The hand is a Cartesian spring-damper toward the current target,
//   F_h = sat(K_h·(x_target − x_tip) − B_h·ẋ_tip),   τ_h = Jᵀ·F_h,
// it moves on once the tip has stayed within the tolerance for the dwell, and the script ends when the last
// target is reached (or at its time limit). It knows nothing of the slave's obstacles: it feels them only
// through the coupling, as the arm is held back.
#include <string>
#include <vector>

#include "common/model/manipulator3.hpp"
#include "master/devices.hpp"

namespace forcelink::master {

struct ReachTarget {
  Vec3 at_m = Vec3(0.25, 0.05, 0.10);  ///< [m] in the arm's base frame

  template <class V>
  void visit(V& v) {
    v.vec3("at_m", at_m, config::between(-10, 10), "where the tip should go [m]");
  }
};

struct ReachHand {
  std::vector<ReachTarget> targets;
  double stiffness_npm = 200.0;  ///< K_h [N/m]: a firm but not stiff grip
  double damping_nspm = 20.0;    ///< B_h [N·s/m]
  double max_force_n = 10.0;     ///< [N] what the hand pushes with at most
  double tolerance_m = 0.01;     ///< [m] reached: within this
  double dwell_s = 0.2;          ///< [s] for this long
  double time_limit_s = 30.0;    ///< [s] the script gives up after this

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.list("targets", targets, 0, "the points the hand takes the tip to, in order");
    v.number("stiffness_npm", stiffness_npm, non_negative(1e5), "hand stiffness K_h [N/m]");
    v.number("damping_nspm", damping_nspm, non_negative(1e4), "hand damping B_h [N*s/m]");
    v.number("max_force_n", max_force_n, positive(1e3), "largest hand force [N]");
    v.number("tolerance_m", tolerance_m, positive(1), "distance counted as reached [m]");
    v.number("dwell_s", dwell_s, non_negative(60), "time to stay within it [s]");
    v.number("time_limit_s", time_limit_s, positive(3600), "the script gives up after this [s]");
  }
};

struct Manipulator3DeviceSettings {
  Manipulator3Params arm;
  ReachHand hand;

  template <class V>
  void visit(V& v) {
    v.section("arm", arm, "the master arm (identical to the slave's, without obstacles)");
    v.section("hand", hand, "the scripted hand at the tip");
  }
};

class Manipulator3Device final : public Device, public Scenario {
 public:
  static Rig rig(const Manipulator3DeviceSettings& settings, const DeviceContext& context);
  Manipulator3Device(const Manipulator3DeviceSettings& settings, const DeviceLimits& limits);

  [[nodiscard]] std::string name() const override { return "manipulator3-master"; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  [[nodiscard]] HandleState read() const override;
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] bool finished() const override;
  [[nodiscard]] const char* end_reason() const override;

  /// [N] the hand's force on the tip this tick (what the operator holds against).
  [[nodiscard]] const Vec3& hand_force() const { return hand_force_; }
  [[nodiscard]] Vec3 tip() const { return arm_.kinematics().tip(arm_.joints()); }
  [[nodiscard]] std::size_t targets_reached() const { return next_; }

 private:
  Manipulator3 arm_;
  ReachHand hand_;
  DeviceLimits limits_;
  std::size_t next_ = 0;
  double within_s_ = 0.0, t_ = 0.0;
  Vec3 hand_force_ = Vec3::Zero();
};

}  // namespace forcelink::master
