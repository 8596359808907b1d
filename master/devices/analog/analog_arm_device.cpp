#include "master/devices/analog/analog_arm_device.hpp"

#include <spdlog/spdlog.h>

namespace forcelink::master {

Rig AnalogArmDevice::rig(const AnalogArmSettings& settings, const DeviceContext& context) {
  return {std::make_shared<AnalogArmDevice>(settings, context.limits), nullptr};  // a person holds it
}

AnalogArmDevice::AnalogArmDevice(const AnalogArmSettings& settings, const DeviceLimits& limits)
    : limits_(limits), joint_(settings, "device") {}

HandleState AnalogArmDevice::read() const {
  HandleState h;
  h.position = {joint_.angle_rad(), 0, 0};
  h.ready = joint_.fault().empty();
  return h;  // no tachometer: the controller estimates the rate
}

void AnalogArmDevice::sense() {
  if (!joint_.fault().empty()) return;
  if (!joint_.sense(dt_)) spdlog::error("analog_arm: {}", joint_.fault());
}

void AnalogArmDevice::render(const Vec3& force, double dt) {
  dt_ = dt;  // the tick's period, for the next read's plausibility
  if (!joint_.fault().empty()) return;
  if (!joint_.command(force.x())) spdlog::error("analog_arm: {}", joint_.fault());
}

}  // namespace forcelink::master
