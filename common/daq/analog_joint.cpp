#include "common/daq/analog_joint.hpp"

#include "common/error.hpp"

namespace forcelink::daq {

AnalogJoint::AnalogJoint(const AnalogJointSettings& settings, const std::string& who)
    : settings_(settings), who_(who), board_(settings.board) {
  board_.add_output(settings.torque_output, settings.output_limit_v, who + ".torque_output");
  board_.add_input(settings.angle_input, who + ".angle_input");
  if (settings.torque_sensor.wired) board_.add_input(settings.torque_sensor.input, who + ".torque_sensor");
  if (settings.amplifier_enable.wired()) {
    board_.add_line(settings.amplifier_enable, who + ".amplifier_enable");
    has_line_ = true;
  }
  if (!sense()) throw DeviceError(fault_);  // the first reading, at 0 V, before the amplifier is enabled
  if (has_line_ && !board_.set_line(0, true))
    throw DeviceError(board_.path() + ", " + who + ".amplifier_enable: the line cannot be set high");
}

bool AnalogJoint::sense() noexcept {
  if (!fault_.empty()) return false;
  double in[2] = {};
  try {
    board_.read(in);
  } catch (const std::exception& e) {
    fail(std::string("device lost: ") + e.what());
    return false;
  }
  const char* const names[] = {"angle_input", "torque_sensor"};
  for (std::size_t i = 0; i < (settings_.torque_sensor.wired ? 2u : 1u); ++i)
    if (board_.input_at_end(i)) {
      fail("device fault: " + board_.path() + ", " + who_ + "." + names[i] +
           " reads the end of its range (a broken wire" +
           (i == 0 ? ", or the potentiometer past its end)" : ")"));
      return false;
    }
  angle_rad_ = settings_.rad_per_volt * in[0] + settings_.angle_offset_rad;
  sensed_nm_ = settings_.torque_sensor.wired
                   ? settings_.torque_sensor.nm_per_volt * in[1] + settings_.torque_sensor.offset_nm
                   : 0.0;
  return true;
}

bool AnalogJoint::command(double torque_nm) noexcept {
  if (!fault_.empty()) return false;
  const double out[] = {torque_nm / settings_.nm_per_volt};
  try {
    board_.write(out);
  } catch (const std::exception& e) {
    fail(std::string("device lost: ") + e.what());
    return false;
  }
  return true;
}

void AnalogJoint::standby(bool on) noexcept {
  if (!fault_.empty()) return;
  if (on) board_.zero_outputs();
  if (has_line_) board_.set_line(0, !on);
}

void AnalogJoint::fail(std::string why) noexcept {
  fault_ = std::move(why);
  board_.zero_outputs();
  if (has_line_) board_.set_line(0, false);
}

}  // namespace forcelink::daq
