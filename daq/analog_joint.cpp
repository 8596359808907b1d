#include "daq/analog_joint.hpp"

#include <cmath>
#include <cstdio>

#include "common/error.hpp"

namespace forcelink::daq {

AnalogJoint::AnalogJoint(const AnalogJointSettings& settings, const std::string& who)
    : AnalogJoint(settings, who, ConfigureOnly{}) {
  activate();
}

AnalogJoint::AnalogJoint(const AnalogJointSettings& settings, const std::string& who, ConfigureOnly)
    : settings_(settings), who_(who), board_(settings.board, settings.calibration_file) {
  board_.add_output(settings.torque_output, settings.output_limit_v, who + ".torque_output");
  board_.add_input(settings.angle_input, who + ".angle_input");
  if (settings.torque_sensor.wired) board_.add_input(settings.torque_sensor.input, who + ".torque_sensor");
  if (settings.amplifier_enable.wired()) {
    board_.add_line(settings.amplifier_enable, who + ".amplifier_enable");
    has_line_ = true;
  }
  max_rate_rad_s_ = settings.plausibility.max_rate_rad_s > 0
                        ? settings.plausibility.max_rate_rad_s
                        : derived_max_rate_rad_s(settings, board_.input_span_v(0));
}

void AnalogJoint::activate() {
  if (active_) return;
  if (!sense(0.0)) throw DeviceError(fault_);  // the first reading, at 0 V, before the amplifier is enabled
  if (has_line_ && !board_.set_line(0, true))
    throw DeviceError(board_.path() + ", " + who_ + ".amplifier_enable: the line cannot be set high");
  active_ = true;
}

double AnalogJoint::derived_max_rate_rad_s(const AnalogJointSettings& s, double input_span_v) {
  const double torque_nm = s.output_limit_v * std::abs(s.nm_per_volt);
  const double travel_rad = input_span_v * std::abs(s.rad_per_volt);
  return std::sqrt(2 * torque_nm / s.plausibility.inertia_kgm2 * travel_rad);
}

bool AnalogJoint::plausible(double angle, double dt) noexcept {
  const auto now = std::chrono::steady_clock::now();
  const bool first = !has_angle_ || dt <= 0;
  const double since = std::chrono::duration<double>(now - read_at_).count();
  read_at_ = now;
  has_angle_ = true;
  if (first) return true;
  const double moved = std::abs(angle - angle_rad_), interval = std::max(dt, since);
  if (moved <= max_rate_rad_s_ * interval) return true;
  char what[160];
  std::snprintf(what, sizeof what, "moved %.3g rad in %.3g ms (%.3g rad/s, beyond max_rate_rad_s %.3g)",
                moved, interval * 1e3, moved / interval, max_rate_rad_s_);
  fail(FaultKind::kImplausible, board_.path() + ", " + who_ + ".angle_input " + what +
       ": a broken wire (an open input on a multiplexed board floats or reads the channel before it), or "
       "a loose wiper");
  return false;
}

bool AnalogJoint::sense(double dt) noexcept {
  if (!fault_.empty()) return false;
  double in[2] = {};
  try {
    board_.read(in);
  } catch (const std::exception& e) {
    fail(FaultKind::kLost, e.what());
    return false;
  }
  const char* const names[] = {"angle_input", "torque_sensor"};
  for (std::size_t i = 0; i < (settings_.torque_sensor.wired ? 2u : 1u); ++i)
    if (board_.input_at_end(i)) {
      fail(FaultKind::kImplausible, board_.path() + ", " + who_ + "." + names[i] +
           " reads the end of its range (a broken wire" +
           (i == 0 ? ", or the potentiometer past its end)" : ")"));
      return false;
    }
  const double angle = settings_.rad_per_volt * in[0] + settings_.angle_offset_rad;
  if (!plausible(angle, dt)) return false;
  angle_rad_ = angle;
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
    fail(FaultKind::kLost, e.what());
    return false;
  }
  return true;
}

void AnalogJoint::standby(bool on) noexcept {
  if (!fault_.empty()) return;
  if (on) board_.zero_outputs();
  if (has_line_) board_.set_line(0, !on);
}

void AnalogJoint::fail(FaultKind kind, const std::string& detail) noexcept {
  fault_ = std::string(to_string(kind)) + ": " + detail;
  fault_kind_ = kind;
  board_.zero_outputs();
  if (has_line_) board_.set_line(0, false);
}

}  // namespace forcelink::daq
