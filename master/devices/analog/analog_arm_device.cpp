#include "master/devices/analog/analog_arm_device.hpp"

#include <spdlog/spdlog.h>

namespace forcelink::master {

namespace {

class ConfiguredAnalogArm final : public ConfiguredDevice {
 public:
  ConfiguredAnalogArm(const AnalogArmSettings& settings, const DeviceLimits& limits)
      : joint_(std::make_unique<daq::AnalogJoint>(settings, "device", ConfigureOnly{})), limits_(limits) {}

  Rig activate(const DeviceContext& /*context*/) override {
    return {std::make_shared<AnalogArmDevice>(std::move(joint_), limits_), nullptr};  // a person holds it
  }

 private:
  std::unique_ptr<daq::AnalogJoint> joint_;
  DeviceLimits limits_;
};

}  // namespace

ConfiguredDevicePtr AnalogArmDevice::configure(const AnalogArmSettings& settings, const DeviceSetup& setup) {
  return std::make_unique<ConfiguredAnalogArm>(settings, setup.limits);
}

AnalogArmDevice::AnalogArmDevice(const AnalogArmSettings& settings, const DeviceLimits& limits)
    : AnalogArmDevice(std::make_unique<daq::AnalogJoint>(settings, "device", ConfigureOnly{}), limits) {}

AnalogArmDevice::AnalogArmDevice(std::unique_ptr<daq::AnalogJoint> configured, const DeviceLimits& limits)
    : limits_(limits), joint_(std::move(configured)) {
  joint_->activate();
}

HandleState AnalogArmDevice::read() const {
  HandleState h;
  h.position = {joint_->angle_rad(), 0, 0};
  h.ready = joint_->fault().empty();
  return h;  // no tachometer: the controller estimates the rate
}

void AnalogArmDevice::sense() {
  if (!joint_->fault().empty()) return;
  if (!joint_->sense(dt_)) spdlog::error("analog_arm: {}", joint_->fault());
}

void AnalogArmDevice::render(const Vec3& force, double dt) {
  dt_ = dt;  // the tick's period, for the next read's plausibility
  if (!joint_->fault().empty()) return;
  if (!joint_->command(force.x())) spdlog::error("analog_arm: {}", joint_->fault());
}

}  // namespace forcelink::master
