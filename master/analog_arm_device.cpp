#include "master/analog_arm_device.hpp"

#include <spdlog/spdlog.h>

#include "common/error.hpp"

namespace forcelink::master {

Rig AnalogArmDevice::rig(const AnalogArmSettings& settings, const DeviceContext& context) {
  return {std::make_shared<AnalogArmDevice>(settings, context.limits), nullptr};  // a person holds it
}

AnalogArmDevice::AnalogArmDevice(const AnalogArmSettings& settings, const DeviceLimits& limits)
    : settings_(settings), limits_(limits), board_(settings.board) {
  board_.add_input(settings.angle_input, "angle_input");
  board_.add_output(settings.torque_output, settings.output_limit_v, "torque_output");
  exchange(0.0);  // the first angle, at 0 V
  if (!fault_.empty()) throw DeviceError(fault_);
}

HandleState AnalogArmDevice::read() const {
  HandleState h;
  h.position = {angle_rad_, 0, 0};
  h.ready = fault_.empty();
  return h;  // no tachometer: the controller estimates the rate
}

void AnalogArmDevice::exchange(double volts) {
  const double out[] = {volts};
  double in[1] = {};
  try {
    board_.exchange(out, in);
  } catch (const DeviceError& e) {
    fault_ = std::string("device lost: ") + e.what();
    return;
  }
  if (board_.input_at_end(0)) {
    fault_ = "device fault: " + board_.path() +
             " angle_input reads the end of its range (a broken wire, or the potentiometer past its end)";
    return;
  }
  angle_rad_ = settings_.rad_per_volt * in[0] + settings_.angle_offset_rad;
}

void AnalogArmDevice::render(const Vec3& force, double /*dt*/) {
  if (!fault_.empty()) return;
  exchange(force.x() / settings_.nm_per_volt);
  if (!fault_.empty()) {
    board_.zero_outputs();
    spdlog::error("analog_arm: {}", fault_);
  }
}

}  // namespace forcelink::master
