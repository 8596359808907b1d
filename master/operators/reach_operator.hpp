#pragma once
// A person doing seed 001's reach task with a Cartesian handle (device.kind: reach_operator, or the hand on
// the simulated Falcon): the slave is the 3-DOF arm in its Cartesian frame, coupled at its tip to the handle
// through the mapping's workspace (x_d = origin + scale·R·p). The operator sees only the slave's feedback
// (its tip, after a visual delay); first holds the handle where the tip is, so the master can engage; then
// does the task's reach with common/model/reach_plan.hpp, aiming the handle at the point the mapping turns
// into the plan's goal. The hand is a spring-damper on a handle of mass m,
//   m·p̈ = sat(K_h·(p* − p) − B_h·ṗ) + F_render,   p* = clamp(R_wsᵀ(x_goal − origin)/scale, workspace),
// so the obstacle that holds the slave back is felt as the coupling's pull on the hand.
#include <string>
#include <vector>

#include "common/model/reach_plan.hpp"
#include "master/control/mapping.hpp"
#include "master/devices/devices.hpp"
#include "master/devices/reach_task.hpp"
#include "master/devices/sim/manipulator3_device.hpp"

namespace forcelink::master {

struct ReachOperatorSettings {
  double handle_mass_kg = 0.3;  ///< [kg] handle and hand together (the Falcon's handle and a hand on it)
  double vision_delay_s = 0.1;  ///< [s] what the operator sees of the slave is this old
  ReachHand hand{.stiffness_npm = 300.0, .damping_nspm = 8.0, .max_force_n = 8.0, .reach = {}};

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("handle_mass_kg", handle_mass_kg, positive(100), "handle and hand moving together [kg]");
    v.number("vision_delay_s", vision_delay_s, non_negative(2), "age of what the operator sees [s]");
    v.section("hand", hand, "the hand on the handle");
  }
};

class ReachOperator final : public Device, public Scenario {
 public:
  static Rig rig(const ReachOperatorSettings& settings, const DeviceContext& context);
  ReachOperator(const ReachOperatorSettings& settings, const TaskConfig& task, const MappingConfig& mapping,
                const DeviceLimits& limits, double dt);

  [[nodiscard]] std::string name() const override { return "reach-operator"; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  void observe(const protocol::EnvFeedback& feedback, double t) override;
  [[nodiscard]] HandleState read() const override { return {position_, velocity_, true}; }
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] bool finished() const override { return plan_.done() || t_ >= time_limit_s_; }
  [[nodiscard]] ScenarioEnd end_reason() const override;

  [[nodiscard]] const ReachPlan& plan() const { return plan_; }
  [[nodiscard]] bool aligned() const { return aligned_; }
  [[nodiscard]] const Vec3& hand_force() const { return hand_force_; }

 private:
  ReachOperatorSettings s_;
  Mapping mapping_;
  ReachPlan plan_;
  double time_limit_s_;
  DeviceLimits limits_;
  std::vector<Vec3> seen_;  // delay line of the tip as seen, sized at construction
  std::size_t head_ = 0;
  bool seen_anything_ = false, aligned_ = false;
  double still_s_ = 0.0, t_ = 0.0;
  Vec3 position_ = Vec3::Zero(), velocity_ = Vec3::Zero(), hand_force_ = Vec3::Zero();
};

}  // namespace forcelink::master
