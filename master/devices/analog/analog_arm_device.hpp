#pragma once
// Seed 001's 1-DOF master arm on a ±10 V board (device.kind: analog_arm; docs/DEVICES.md): one analog joint
// (daq/analog_joint.hpp) — each tick the angle in (sense), then the torque computed from it out
// (render). A fault
// (an input at the end of its range, a board that stops answering) puts 0 V out and ends the trial.
#include <string>

#include "daq/analog_joint.hpp"
#include "master/devices/devices.hpp"

namespace forcelink::master {

using AnalogArmSettings = daq::AnalogJointSettings;

class AnalogArmDevice final : public Device {
 public:
  static Rig rig(const AnalogArmSettings& settings, const DeviceContext& context);
  AnalogArmDevice(const AnalogArmSettings& settings, const DeviceLimits& limits);

  [[nodiscard]] std::string name() const override { return "analog_arm"; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  void sense() override;
  [[nodiscard]] HandleState read() const override;
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] const char* fault() const override {
    return joint_.fault().empty() ? nullptr : joint_.fault().c_str();
  }
  /// 0 V on the converter as soon as the loop has ended (it would hold the last torque until the close).
  void stop_rendering() override { joint_.relax(); }

 private:
  DeviceLimits limits_;
  daq::AnalogJoint joint_;
  double dt_ = 0.0;  // [s] the last render's tick (0: none yet, the first read is not checked)
};

}  // namespace forcelink::master
