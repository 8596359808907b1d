#pragma once
// The real slave arm of seed 001's prototype on a ±10 V board (environment.model: analog_arm;
// docs/DEVICES.md): each tick reads the angle first (sense) and then writes the demanded joint torque τ_s,
// computed from that angle, to the amplifier (step; daq/analog_joint.hpp). It returns the measured
// angle, the rate and the torque the arm exerts on its environment — the torque sensor's reading where one is
// wired, otherwise the disturbance observer's estimate from the arm's model
// (common/model/disturbance_observer.hpp). The same axes as arm1dof: x is the angle [rad], the rate [rad/s]
// and the torque [N·m].
//
// It is one physical arm (slave/hardware_environment.hpp): the real-time loop owns it, and a lockstep
// controller borrows it. Configuring opens the board and checks its channels; activating reads the first
// angle and enables the amplifier; deactivating puts 0 V out. A fault — an input at the end of its range, a
// board that stops answering — puts 0 V out, drops the amplifier's enable line, and flags every later
// feedback as a fault.
#include <string>

#include "common/model/disturbance_observer.hpp"
#include "daq/analog_joint.hpp"
#include "slave/hardware_environment.hpp"

namespace forcelink::slave {

struct AnalogArmParams {
  daq::AnalogJointSettings joint;
  DisturbanceObserverParams observer;
  double contact_threshold_nm = 0.005;  ///< [N·m] an environment torque above this is contact

  template <class V>
  void visit(V& v) {
    using namespace config;
    joint.visit(v);
    v.section("observer", observer, "the disturbance observer's model of the arm (when no sensor is wired)");
    v.number("contact_threshold_nm", contact_threshold_nm, non_negative(1e3),
             "environment torque above which the arm is in contact [N*m]");
  }
};

class AnalogArm final : public HardwareEnvironment {
 public:
  /// Configures and activates (tools, tests).
  explicit AnalogArm(const AnalogArmParams& p);
  /// Configures only (the registry's row): activate() before the first step. Throws DeviceError.
  AnalogArm(const AnalogArmParams& p, ConfigureOnly);

  void sense(double dt) noexcept override;
  const EnvState& step(const Vec3& demand, double dt) noexcept override;
  [[nodiscard]] const EnvState& state() const noexcept override { return state_; }
  [[nodiscard]] std::string name() const override { return "analog_arm"; }
  [[nodiscard]] ParameterList parameters() const override;
  /// The Welcome's parameters for p, without opening the board (the kind's description). Defined here: the
  /// registry's row describes the kind in programs that do not link the board's code.
  [[nodiscard]] static ParameterList welcome_parameters(const AnalogArmParams& p) {
    ParameterList list = config::collect_numbers(p.observer);  // J and B under arm1dof's keys
    list.emplace_back("rad_per_volt", p.joint.rad_per_volt);
    list.emplace_back("nm_per_volt", p.joint.nm_per_volt);
    list.emplace_back("output_limit_v", p.joint.output_limit_v);
    list.emplace_back("torque_sensor", p.joint.torque_sensor.wired ? 1.0 : 0.0);
    return list;
  }
  void activate() override;
  void deactivate() noexcept override { joint_.relax(); }
  void standby(bool on) noexcept override { joint_.standby(on); }
  [[nodiscard]] Fault fault() const noexcept override { return joint_.failure(); }

 private:
  AnalogArmParams p_;
  daq::AnalogJoint joint_;
  DisturbanceObserver observer_;
  EnvState state_;
};

}  // namespace forcelink::slave
