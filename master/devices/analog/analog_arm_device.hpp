#pragma once
// Seed 001's 1-DOF master arm on a ±10 V board (device.kind: analog_arm; docs/DEVICES.md): one analog joint
// (daq/analog_joint.hpp) — each tick the angle in (sense), then the torque computed from it out
// (render). A fault (an input at the end of its range, a board that stops answering) puts 0 V out and ends
// the trial.
//
// Its lifecycle (master/devices/device.hpp): configure opens the comedi node and checks the subdevices, channels and
// ranges the settings name (before any network step); activate reads the first angle and raises the
// amplifier's enable line; deactivate puts 0 V out; a fault of the joint is the fault state.
#include <memory>
#include <string>

#include "daq/analog_joint.hpp"
#include "master/devices/devices.hpp"

namespace forcelink::master {

using AnalogArmSettings = daq::AnalogJointSettings;

class AnalogArmDevice final : public Device {
 public:
  /// The registry's configure: the joint opened and checked (DeviceError naming what is missing).
  static ConfiguredDevicePtr configure(const AnalogArmSettings& settings, const DeviceSetup& setup);
  /// Configures and activates (tools, tests).
  AnalogArmDevice(const AnalogArmSettings& settings, const DeviceLimits& limits);
  /// Activates a configured joint (the first angle in, the amplifier enabled); throws DeviceError.
  AnalogArmDevice(std::unique_ptr<daq::AnalogJoint> configured, const DeviceLimits& limits);

  [[nodiscard]] std::string name() const override { return "analog_arm"; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  void sense() override;
  [[nodiscard]] HandleState read() const override;
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] Fault fault() const override { return joint_->failure(); }
  /// 0 V on the converter as soon as the loop has ended (it would hold the last torque until the close).
  void deactivate() override { joint_->relax(); }

 private:
  DeviceLimits limits_;
  std::unique_ptr<daq::AnalogJoint> joint_;
  double dt_ = 0.0;  // [s] the last render's tick (0: none yet, the first read is not checked)
};

}  // namespace forcelink::master
