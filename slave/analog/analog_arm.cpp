#include "slave/analog/analog_arm.hpp"

#include <cmath>

namespace forcelink::slave {

AnalogArm::AnalogArm(const AnalogArmParams& p) : AnalogArm(p, ConfigureOnly{}) {
  activate();
}

AnalogArm::AnalogArm(const AnalogArmParams& p, ConfigureOnly)
    : p_(p), joint_(p.joint, "environment.analog_arm", ConfigureOnly{}), observer_(p.observer) {}

void AnalogArm::activate() {
  if (joint_.active()) return;
  joint_.activate();
  observer_.reset(joint_.angle_rad());
  state_.position = {joint_.angle_rad(), 0, 0};
}

void AnalogArm::sense(double dt) noexcept {
  if (!joint_.sense(dt)) return;  // faulted: 0 V is out, the feedback says fault
  const double angle = joint_.angle_rad();
  // The torque that moved the arm to this angle: the one held since the last tick, as the converter put it
  // out (after the limit and the converter's range), so a saturated amplifier is not mistaken for a push.
  observer_.update(joint_.held_torque_nm(), angle, dt);
  const double env = joint_.has_torque_sensor() ? joint_.sensed_torque_nm() : observer_.disturbance();
  // The rate as the backward difference of the measured angle: its noise is one input step a tick
  // (0.09 rad/s at 1 kHz), its lag half a tick. The observer's ω̂ is smoother but lags at every contact (its
  // model has no wall), and the coupling's damper on a light arm needs the freshest rate.
  state_.velocity = {dt > 0 ? (angle - state_.position.x()) / dt : 0.0, 0, 0};
  state_.position = {angle, 0, 0};
  state_.env_force = {env, 0, 0};
  state_.in_contact = std::abs(env) > p_.contact_threshold_nm;
  state_.depth = 0.0;  // where the environment begins is not known to a real arm
}

const EnvState& AnalogArm::step(const Vec3& demand, double /*dt*/) noexcept {
  joint_.command(demand.x());  // held until the next tick; the state stays the one this tick read
  return state_;
}

ParameterList AnalogArm::parameters() const {
  return welcome_parameters(p_);
}

}  // namespace forcelink::slave
