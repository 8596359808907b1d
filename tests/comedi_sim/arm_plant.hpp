#pragma once
// Seed 001's 1-DOF arm as a simulated board sees it: the board's output 0 drives an amplifier and a motor
// (τ = nm_per_volt·V), a potentiometer on input 0 reads the angle (V = (θ − offset)/rad_per_volt), an
// optional torque sensor on input 1 reads the torque the arm puts on its wall. A person may push it too
// (`push`, a torque in time). Its clock is either each instruction list (one tick of `cycle_s`: lockstep) or
// the wall clock between lists (real time).
#include <chrono>
#include <functional>
#include <span>

#include "common/daq/analog_joint.hpp"
#include "common/model/rotary_arm.hpp"

namespace forcelink::comedi_sim {

class ArmPlant {
 public:
  using Push = std::function<double(double t)>;  ///< [N·m] the person's torque at time t [s]

  ArmPlant(const RotaryArmParams& arm, const daq::AnalogJointSettings& wiring, double cycle_s,
           bool wall_clock, Push push = nullptr)
      : arm_(arm), wiring_(wiring), cycle_s_(cycle_s), wall_clock_(wall_clock), push_(std::move(push)) {}

  /// The board's plant callback: outputs [V] in, inputs [V] out.
  void operator()(std::span<const double> out, std::span<double> in) {
    const double dt = elapsed();
    const double push = push_ ? push_(t_) : 0.0;
    if (dt > 0) arm_.step(push + out[0] * wiring_.nm_per_volt, dt);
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
  double elapsed() {
    if (!wall_clock_) return started_ ? cycle_s_ : (started_ = true, 0.0);  // the first list reads at rest
    const auto now = std::chrono::steady_clock::now();
    const double dt = started_ ? std::chrono::duration<double>(now - last_).count() : 0.0;
    started_ = true;
    last_ = now;
    return std::min(dt, 0.05);  // a stalled process does not fling the arm
  }

  RotaryArm arm_;
  daq::AnalogJointSettings wiring_;
  double cycle_s_;
  bool wall_clock_;
  Push push_;
  double t_ = 0.0;
  bool started_ = false;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace forcelink::comedi_sim
