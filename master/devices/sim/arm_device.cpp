#include "master/devices/sim/arm_device.hpp"

#include <cmath>

namespace forcelink::master {

double TorqueProfile::at(double t) const {
  if (shape == TorqueShape::kSine) return amplitude_nm * std::sin(2.0 * M_PI * frequency_hz * t);
  return amplitude_nm;
}

Rig ArmDevice::rig(const ArmDeviceSettings& settings, const DeviceContext& c) {
  return simulated_rig<ArmDevice>(settings.arm, settings.torque, c.limits);
}

ArmDevice::ArmDevice(const RotaryArmParams& arm, const TorqueProfile& profile, const DeviceLimits& limits)
    : arm_(arm), profile_(profile), limits_(limits) {}

HandleState ArmDevice::read() const {
  return {{arm_.angle(), 0, 0}, {arm_.rate(), 0, 0}, true};
}

void ArmDevice::render(const Vec3& force, double dt) {
  // The operator's torque is held over the tick like the rendered one (both are sampled at the control rate).
  arm_.step(profile_.at(t_) + force.x(), dt);
  t_ += dt;
}

}  // namespace forcelink::master
