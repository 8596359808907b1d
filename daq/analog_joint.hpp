#pragma once
// One joint of a ±10 V arm on a DAQ board, as seed 001's prototype wires it (docs/DEVICES.md): a
// potentiometer on an analog input gives the angle, θ = rad_per_volt·V + angle_offset_rad; the torque goes
// out on an analog output through the amplifier and the motor, V = τ / nm_per_volt, clamped to
// output_limit_v before conversion; an optional torque sensor on a second input; an optional digital line
// that enables the amplifier, high only while the joint runs without a fault. A tick reads first (sense),
// and then writes the torque computed from what it read (command): two instruction lists. An input at the end
// of its range (a broken wire, the pot past its end) is a fault: 0 V, the enable line low, and nothing more
// goes out. So is an angle that moved between two reads faster than the arm can (max_rate_rad_s): a broken
// wire on a multiplexed board does not read the end of the range but floats, or reads the channel converted
// before it (docs/DEVICES.md, "A broken wire"). The master's analog_arm device and the slave's analog_arm
// environment are both this joint.
#include <chrono>
#include <string>

#include "common/model/seed_values.hpp"
#include "daq/comedi_board.hpp"
#include "common/rt/configure_only.hpp"
#include "common/rt/fault.hpp"

namespace forcelink::daq {

/// What the angle may do between two reads (docs/MODELS.md, "The angle's plausibility").
struct AnglePlausibility {
  /// [rad/s] a rate between two reads beyond this is a fault; 0: derived, the rate the motor's full torque
  /// reaches from rest across the potentiometer's whole travel, ω = √(2·(τ_max/J)·travel).
  double max_rate_rad_s = 0.0;
  double inertia_kgm2 = seed::kSlaveInertiaKgm2;  ///< J [kg·m²] for the derived default (Table 1: m_e)

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("max_rate_rad_s", max_rate_rad_s, non_negative(1e6),
             "fault when the angle moves faster than this between two reads [rad/s] (0: derived from "
             "output_limit_v, nm_per_volt, inertia_kgm2 and the input's travel)");
    v.number("inertia_kgm2", inertia_kgm2, positive(), "the arm's inertia J, for the derived rate [kg*m^2]");
  }
};

/// A torque sensor (or a current sense) on an analog input: τ = nm_per_volt·V + offset_nm.
struct TorqueSensor {
  bool wired = false;
  AnalogChannel input{-1, 1, 0, Reference::kGround};
  double nm_per_volt = 0.1;  ///< [N·m/V]
  double offset_nm = 0.0;    ///< [N·m] the reading at 0 V

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.flag("wired", wired, "a torque sensor is wired (otherwise the torque is estimated, if at all)");
    v.section("input", input, "the sensor's analog input");
    v.number("nm_per_volt", nm_per_volt, between(-1e3, 1e3), "sensor gain [N*m/V]");
    v.number("offset_nm", offset_nm, between(-1e3, 1e3), "sensor reading at 0 V [N*m]");
  }
};

struct AnalogJointSettings {
  std::string board = "/dev/comedi0";
  std::string calibration_file;  ///< empty: where comedilib keeps the board's (/var/lib/comedi/calibrations)
  AnalogChannel angle_input;
  double rad_per_volt = 0.3;      ///< [rad/V] the potentiometer's calibration
  double angle_offset_rad = 0.0;  ///< [rad] the angle at 0 V
  AnalogChannel torque_output;
  double nm_per_volt = 0.01;     ///< [N·m/V] amplifier gain × motor torque constant
  double output_limit_v = 10.0;  ///< [V] no command beyond this reaches the converter
  DigitalLine amplifier_enable;
  TorqueSensor torque_sensor;
  AnglePlausibility plausibility;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.text("board", board, "the comedi device node");
    v.text(
        "calibration_file", calibration_file,
        "the board's calibration file (comedi_calibrate, comedi_soft_calibrate); empty: comedilib's default "
        "path for the board");
    v.section("angle_input", angle_input, "the potentiometer's analog input");
    v.number("rad_per_volt", rad_per_volt, between(-1e3, 1e3), "angle calibration: gain [rad/V]");
    v.require(rad_per_volt != 0 ? "" : "must not be 0", "rad_per_volt");
    v.number("angle_offset_rad", angle_offset_rad, between(-100, 100),
             "angle calibration: angle at 0 V [rad]");
    v.section("torque_output", torque_output, "the amplifier's analog output");
    v.number("nm_per_volt", nm_per_volt, between(-1e3, 1e3), "amplifier gain x torque constant [N*m/V]");
    v.require(nm_per_volt != 0 ? "" : "must not be 0", "nm_per_volt");
    v.number("output_limit_v", output_limit_v, positive(10), "largest output voltage [V]");
    v.section("amplifier_enable", amplifier_enable,
              "a digital line held high while the daemon runs (channel -1: not wired)");
    v.section("torque_sensor", torque_sensor, "an optional torque sensor or current sense");
    v.section("plausibility", plausibility,
              "the fastest the angle may move between two reads (broken wires)");
  }
};

/// A hardware component's lifecycle (docs/ARCHITECTURE.md, "Hardware lifecycle"): configure opens the board
/// and checks its channels, activate takes the first reading and enables the amplifier.
class AnalogJoint {
 public:
  /// Configures and activates (the slave's arm, tools, tests).
  AnalogJoint(const AnalogJointSettings& settings, const std::string& who);
  /// Configures only: opens the board and its channels as the settings name them — the node, each
  /// subdevice, channel and range (0 V out, the enable line low). Throws DeviceError naming what is missing.
  AnalogJoint(const AnalogJointSettings& settings, const std::string& who, ConfigureOnly);
  /// Activates: reads the first angle at 0 V, then raises the enable line. Throws DeviceError (a first
  /// reading at the end of its range, a line that cannot be set). Once: a second call does nothing.
  void activate();
  [[nodiscard]] bool active() const noexcept { return active_; }
  ~AnalogJoint() = default;  // the board puts 0 V out and the line low when it closes

  /// The start of a tick, dt [s] after the last (0: the first read): the angle (and the sensor's torque) in.
  /// False on a fault: then 0 V is out, the enable line is low, fault() says why, and later calls do nothing.
  bool sense(double dt) noexcept;
  /// The end of a tick: `torque_nm` out, held until the next command. False on a fault, as sense().
  bool command(double torque_nm) noexcept;
  /// 0 V on the output now, the joint still running (a disengaged master, a tripped watchdog).
  void relax() noexcept { command(0.0); }
  /// While `on`: 0 V and the enable line low (the process is about to stop); off: the line high again, the
  /// output at 0 V until the next command. Nothing on a faulted joint (it stays safe).
  void standby(bool on) noexcept;

  [[nodiscard]] double angle_rad() const { return angle_rad_; }
  /// [N·m] the torque sensor's reading (0 when none is wired).
  [[nodiscard]] double sensed_torque_nm() const { return sensed_nm_; }
  [[nodiscard]] bool has_torque_sensor() const { return settings_.torque_sensor.wired; }
  /// The fault's words ("device lost: …"; empty: none).
  [[nodiscard]] const std::string& fault() const { return fault_; }
  /// The fault as a value: its kind and these words.
  [[nodiscard]] Fault failure() const noexcept { return {fault_kind_, fault_.c_str()}; }
  /// [V] what the converter holds since the last command (the value written, after every clamp).
  [[nodiscard]] double output_v() const { return board_.output_v(0); }
  /// [N·m] the torque the held output asks of the amplifier: output_v() · nm_per_volt.
  [[nodiscard]] double held_torque_nm() const { return output_v() * settings_.nm_per_volt; }
  [[nodiscard]] const AnalogJointSettings& settings() const { return settings_; }
  [[nodiscard]] const ComediBoard& board() const { return board_; }
  /// [rad/s] the bound in force: the configured one, or the derived one.
  [[nodiscard]] double max_rate_rad_s() const { return max_rate_rad_s_; }
  /// [rad/s] the derived bound for these settings on an input whose range spans `input_span_v` [V].
  static double derived_max_rate_rad_s(const AnalogJointSettings& s, double input_span_v);

 private:
  /// The fault: `kind`'s words, then `detail`.
  void fail(FaultKind kind, const std::string& detail) noexcept;
  /// False (and a fault) when `angle` is further from the last one than max_rate_rad_s allows over dt, or
  /// the time since the last read if that is longer (a late tick), so that no late read looks fast.
  bool plausible(double angle, double dt) noexcept;

  AnalogJointSettings settings_;
  std::string who_;
  ComediBoard board_;
  bool has_line_ = false;
  double angle_rad_ = 0.0, sensed_nm_ = 0.0;
  double max_rate_rad_s_ = 0.0;
  bool has_angle_ = false;  // a first angle was read
  std::chrono::steady_clock::time_point read_at_{};
  std::string fault_;
  FaultKind fault_kind_ = FaultKind::kNone;
  bool active_ = false;
};

}  // namespace forcelink::daq
