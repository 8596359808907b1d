#pragma once
// Seed 001's 1-DOF master arm on a ±10 V board (device.kind: analog_arm; docs/DEVICES.md): a potentiometer
// on an analog input gives the angle, θ = rad_per_volt·V + angle_offset_rad; the rendered torque goes out on
// an analog output through the amplifier and the motor, V = τ / nm_per_volt, clamped to output_limit_v before
// conversion. One exchange a tick (daq::ComediBoard). An angle input at the end of its range (a broken wire,
// the pot past its end) is a fault: 0 V and the trial ends. 0 V at start and on exit.
#include <memory>
#include <string>

#include "common/daq/comedi_board.hpp"
#include "master/devices.hpp"

namespace forcelink::master {

struct AnalogArmSettings {
  std::string board = "/dev/comedi0";
  daq::AnalogChannel angle_input;
  double rad_per_volt = 0.3;      ///< [rad/V] the potentiometer's calibration
  double angle_offset_rad = 0.0;  ///< [rad] the angle at 0 V
  daq::AnalogChannel torque_output;
  double nm_per_volt = 0.01;     ///< [N·m/V] amplifier gain × motor torque constant
  double output_limit_v = 10.0;  ///< [V] no command beyond this reaches the converter

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("board", board, "the comedi device node");
    v.section("angle_input", angle_input, "the potentiometer's analog input");
    v.number("rad_per_volt", rad_per_volt, between(-1e3, 1e3), "angle calibration: gain [rad/V]");
    v.require(rad_per_volt != 0 ? "" : "must not be 0", "rad_per_volt");
    v.number("angle_offset_rad", angle_offset_rad, between(-100, 100),
             "angle calibration: angle at 0 V [rad]");
    v.section("torque_output", torque_output, "the amplifier's analog output");
    v.number("nm_per_volt", nm_per_volt, between(-1e3, 1e3), "amplifier gain x torque constant [N*m/V]");
    v.require(nm_per_volt != 0 ? "" : "must not be 0", "nm_per_volt");
    v.number("output_limit_v", output_limit_v, positive(10), "largest output voltage [V]");
  }
};

class AnalogArmDevice final : public Device {
 public:
  static Rig rig(const AnalogArmSettings& settings, const DeviceContext& context);
  AnalogArmDevice(const AnalogArmSettings& settings, const DeviceLimits& limits);

  [[nodiscard]] std::string name() const override { return "analog_arm"; }
  [[nodiscard]] DeviceLimits limits() const override { return limits_; }
  [[nodiscard]] HandleState read() const override;
  void render(const Vec3& force, double dt) override;
  [[nodiscard]] const char* fault() const override { return fault_.empty() ? nullptr : fault_.c_str(); }

 private:
  void exchange(double volts);

  AnalogArmSettings settings_;
  DeviceLimits limits_;
  daq::ComediBoard board_;
  double angle_rad_ = 0.0;
  std::string fault_;
};

}  // namespace forcelink::master
