#include "master/operators/reach_operator.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"

namespace forcelink::master {

Rig ReachOperator::rig(const ReachOperatorSettings& settings, const DeviceContext& context) {
  require_arm_frame(context.welcome, /*cartesian=*/true, "device.kind reach_operator");
  require_targets(context.task, "device.kind reach_operator");
  if (context.mapping.kind != MappingKind::kCoupling)
    throw ConfigError(
        "device.kind reach_operator couples the handle to the arm's tip: set mapping.kind: coupling");
  return simulated_rig<ReachOperator>(settings, context.task, context.mapping, context.limits, context.dt);
}

ReachOperator::ReachOperator(const ReachOperatorSettings& settings, const TaskConfig& task,
                             const MappingConfig& mapping, const DeviceLimits& limits, double dt)
    : s_(settings),
      mapping_(mapping),
      plan_(task, settings.hand.reach),
      time_limit_s_(task.max_duration_s),
      limits_(limits),
      seen_(static_cast<std::size_t>(std::lround(settings.vision_delay_s / dt)) + 1, Vec3::Zero()) {}

void ReachOperator::observe(const protocol::EnvFeedback& feedback, double t) {
  if (feedback.model_fault) return;  // no picture of the slave: keep the last
  const Vec3 tip = to_vec(feedback.slave_position_m);
  if (!seen_anything_) std::fill(seen_.begin(), seen_.end(), tip);  // the first look shows the slave at rest
  seen_anything_ = true;
  head_ = (head_ + 1) % seen_.size();
  seen_[head_] = tip;
  t_ = t;
}

void ReachOperator::render(const Vec3& force, double dt) {
  hand_force_.setZero();
  if (seen_anything_ && !plan_.done()) {
    const Vec3& seen = seen_[(head_ + 1) % seen_.size()];  // the oldest slot: delay ticks ago
    Vec3 aim;
    if (!aligned_) {
      // Hold the handle where the slave is, until the master has taken over (the handle still there).
      aim = mapping_.from_slave(seen);
      const bool there = (mapping_.to_slave(position_) - seen).norm() < 1e-3 && velocity_.norm() < 1e-3;
      still_s_ = there ? still_s_ + dt : 0.0;
      aligned_ = still_s_ >= 0.3;
    } else {
      aim = mapping_.from_slave(plan_.update(seen, t_, dt));
    }
    const double half = limits_.workspace_half_m;
    aim = aim.cwiseMax(Vec3::Constant(-half)).cwiseMin(Vec3::Constant(half));
    hand_force_ = s_.hand.stiffness_npm * (aim - position_) - s_.hand.damping_nspm * velocity_;
    cap_magnitude(hand_force_, s_.hand.max_force_n);
  }
  // Semi-implicit Euler: the handle's speed first, then its position.
  velocity_ += dt / s_.handle_mass_kg * (hand_force_ + force);
  position_ += dt * velocity_;
}

ScenarioEnd ReachOperator::end_reason() const {
  return reach_end_reason(plan_);
}

}  // namespace forcelink::master
