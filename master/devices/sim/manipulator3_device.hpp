#pragma once
// Seed 001's 3-DOF master arm, identical to the slave's (device.kind: manipulator3; docs/MODELS.md): a
// simulated manipulator (common/model/manipulator3.hpp, without obstacles) held at its tip by a scripted
// hand that reaches a sequence of targets. The device reads and renders in joint space — θ1, θ2 [rad, N·m],
// d3 [m, N] in x, y, z — so the coupling mapping is joint-space position-position, joint by joint, as the
// 1-DOF prototype's. The operator watches the slave (its tip, from the joints the feedback reports) and does
// the task file's reach with it (common/model/reach_plan.hpp); the hand is a Cartesian spring-damper that
// pulls the master's tip toward the plan's point,
//   F_h = sat(K_h·(x_goal − x_tip) − B_h·ẋ_tip),   τ_h = Jᵀ·F_h,
// and the script ends when every target is reached or given up (or at the task's time limit). It knows
// nothing of the slave's obstacles: it feels them only through the coupling, as the arm is held back, and
// goes over what blocks it.
#include <string>
#include <vector>

#include "common/model/manipulator3.hpp"
#include "common/model/reach_plan.hpp"
#include "master/devices/devices.hpp"

namespace forcelink::master {

struct ReachHand {
  double stiffness_npm = 200.0;  ///< K_h [N/m]: a firm but not stiff grip
  double damping_nspm = 20.0;    ///< B_h [N·s/m]
  double max_force_n = 10.0;     ///< [N] what the hand pushes with at most
  ReachStyle reach;              ///< its pace, and how it gets round what blocks it

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("stiffness_npm", stiffness_npm, non_negative(1e5), "hand stiffness K_h [N/m]");
    v.number("damping_nspm", damping_nspm, non_negative(1e4), "hand damping B_h [N*s/m]");
    v.number("max_force_n", max_force_n, positive(1e3), "largest hand force [N]");
    v.section("reach", reach, "its pace, and what it does when something it cannot see blocks it");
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
  /// Refuses a slave whose arm is not in the joint frame, or a task with no targets.
  static Rig rig(const Manipulator3DeviceSettings& settings, const DeviceContext& context);
  Manipulator3Device(const Manipulator3DeviceSettings& settings, const TaskConfig& task,
                     const DeviceLimits& limits);

  [[nodiscard]] std::string name() const override { return "manipulator3-master"; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  void observe(const protocol::EnvFeedback& feedback, double t) override;
  [[nodiscard]] HandleState read() const override;
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] bool finished() const override;
  [[nodiscard]] ScenarioEnd end_reason() const override;

  /// [N] the hand's force on the tip this tick (what the operator holds against).
  [[nodiscard]] const Vec3& hand_force() const { return hand_force_; }
  [[nodiscard]] Vec3 tip() const { return arm_.kinematics().tip(arm_.joints()); }
  [[nodiscard]] const ReachPlan& plan() const { return plan_; }

 private:
  Manipulator3 arm_;
  ReachHand hand_;
  ReachPlan plan_;
  double time_limit_s_;
  DeviceLimits limits_;
  double t_ = 0.0;
  bool seen_ = false;
  Vec3 seen_tip_ = Vec3::Zero();  // the slave's, as the operator sees it
  Vec3 hand_force_ = Vec3::Zero();
};

}  // namespace forcelink::master
