#pragma once
// Seed 001's 1-DOF arm as a simulated board sees it: the board's output 0 drives an amplifier and a motor
// (τ = nm_per_volt·V), a potentiometer on input 0 reads the angle (V = (θ − offset)/rad_per_volt), an
// optional torque sensor on input 1 reads the torque the arm puts on its wall. A person may push it too
// (`push`, a torque in time). The board brings it on by each interval, on the output held during it.
#include <functional>
#include <span>

#include "common/model/rotary_arm.hpp"
#include "daq/analog_joint.hpp"

namespace forcelink::comedi_sim {

class ArmPlant {
 public:
  using Push = std::function<double(double t)>;  ///< [N·m] the person's torque at time t [s]

  ArmPlant(const RotaryArmParams& arm, const daq::AnalogJointSettings& wiring, Push push = nullptr)
      : arm_(arm), wiring_(wiring), push_(std::move(push)) {}

  /// The board's plant: dt [s] on the volts held, the volts its inputs see out.
  void operator()(std::span<const double> held, double dt, std::span<double> in) {
    const double push = push_ ? push_(t_) : 0.0;
    if (dt > 0) arm_.step(push + held[0] * wiring_.nm_per_volt, dt);
    t_ += dt;
    in[0] = wire_broken ? 10.5 : (arm_.angle() - wiring_.angle_offset_rad) / wiring_.rad_per_volt;
    const auto& sensor = wiring_.torque_sensor;
    if (in.size() > 1)
      in[1] = (arm_.wall_torque(arm_.angle(), arm_.rate()) - sensor.offset_nm) / sensor.nm_per_volt;
  }

  [[nodiscard]] const RotaryArm& arm() const { return arm_; }
  [[nodiscard]] double time() const { return t_; }
  bool wire_broken = false;  ///< the potentiometer's wiper wire is cut: the input reads past +10 V

 private:
  RotaryArm arm_;
  daq::AnalogJointSettings wiring_;
  Push push_;
  double t_ = 0.0;
};

}  // namespace forcelink::comedi_sim
