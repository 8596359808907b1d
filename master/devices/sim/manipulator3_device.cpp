#include "master/devices/sim/manipulator3_device.hpp"

#include "common/error.hpp"
#include "master/devices/reach_task.hpp"

namespace forcelink::master {

namespace {
Manipulator3Params without_obstacles(Manipulator3Params p) {
  p.obstacles.clear();  // the master arm moves in free space: the environment is the slave's
  return p;
}
}  // namespace

Rig Manipulator3Device::rig(const Manipulator3DeviceSettings& settings, const DeviceContext& context) {
  require_arm_frame(context.welcome, /*cartesian=*/false, "device.kind manipulator3");
  require_targets(context.task, "device.kind manipulator3");
  return simulated_rig<Manipulator3Device>(settings, context.task, context.limits);
}

Manipulator3Device::Manipulator3Device(const Manipulator3DeviceSettings& settings, const TaskConfig& task,
                                       const DeviceLimits& limits)
    : arm_(without_obstacles(settings.arm)),
      hand_(settings.hand),
      plan_(task, settings.hand.reach),
      time_limit_s_(task.max_duration_s),
      limits_(limits) {}

void Manipulator3Device::observe(const protocol::EnvFeedback& feedback, double t) {
  t_ = t;
  if (feedback.model_fault) return;  // no picture of the slave: keep the last
  seen_tip_ = arm_.kinematics().tip(to_vec(feedback.slave_position_m));  // the arms are identical
  seen_ = true;
}

HandleState Manipulator3Device::read() const {
  HandleState h;
  h.position = arm_.joints();
  h.velocity = arm_.rates();
  h.velocity_measured = true;
  return h;
}

void Manipulator3Device::render(const Vec3& force, double dt) {
  const Vec3 q = arm_.joints();
  const Eigen::Matrix3d J = arm_.kinematics().jacobian(q);
  const Vec3 tip = arm_.kinematics().tip(q);
  hand_force_.setZero();
  if (seen_ && !plan_.done()) {
    const Vec3 reference = plan_.update(seen_tip_, t_, dt);  // what the operator sees decides the plan
    if (!plan_.done()) {
      hand_force_ = hand_.stiffness_npm * (reference - tip) - hand_.damping_nspm * (J * arm_.rates());
      cap_magnitude(hand_force_, hand_.max_force_n);
    }
  }
  // The hand's effort and the rendered one, both held over the tick.
  arm_.step(J.transpose() * hand_force_ + force, dt);
}

bool Manipulator3Device::finished() const {
  return plan_.done() || t_ >= time_limit_s_;
}

ScenarioEnd Manipulator3Device::end_reason() const {
  return reach_end_reason(plan_);
}

}  // namespace forcelink::master
