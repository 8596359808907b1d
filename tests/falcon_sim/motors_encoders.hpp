#pragma once
// The Falcon's three motors and their encoders as the twin models them (docs/DEVICES.md, "The simulated
// Falcon"), from libnifalcon's published figures: an encoder wheel of 320 slots read in quadrature on the
// motor's shaft (14.25 mm), which turns the arm's drum (110 mm) by its capstan; count 0 at the index mark,
// about 35° of arm angle (FalconGeometry.h, FalconKinematic.h getTheta); a command of −10 000 per N·m of arm
// torque (FalconKinematicStamper.cpp getForces, libnifalcon's empirical scale). The counter starts wherever
// the arm is when the firmware starts and is set to the index's count when the leg passes its index mark in
// homing mode — each leg's offset is unknown to the host until then.
#include <array>
#include <cstdint>

#include "tests/falcon_sim/delta_linkage.hpp"
#include "tests/falcon_sim/novint_packet.hpp"

namespace forcelink::falcon_sim {

struct MotorSpec {
  double slots_per_revolution = 320;        ///< encoder wheel slots; four counts each (quadrature)
  double shaft_diameter_m = 0.01425;        ///< [m] the motor's capstan
  double drum_diameter_m = 0.110;           ///< [m] the arm's drum the capstan drives
  double index_angle_rad = 0.6108652382;    ///< [rad] arm angle of the index mark, count 0 (35°)
  double command_per_nm = -10000.0;         ///< firmware units per N·m of arm torque (sign included)
  double torque_limit_nm = 0.8;             ///< [N·m] the most a motor gives at its arm, whatever is asked
};

class MotorsEncoders {
 public:
  explicit MotorsEncoders(MotorSpec spec = {}) : spec_(spec) {}

  /// [N·m] the arm torques a command gives, each limited to torque_limit_nm.
  [[nodiscard]] JointTorques torques(const HostCommand& c) const;
  /// [N·m] the arm torque a motor command asks for, before the limit.
  [[nodiscard]] double asked_torque(std::int16_t command) const { return command / spec_.command_per_nm; }

  /// The firmware starts counting at arm angles θ: each counter starts from 0 there.
  void start_counting(const JointAngles& theta);
  /// The arms moved to θ. In homing mode, a leg whose arm passed its index mark is homed; a leg's homing is
  /// forgotten when `forget_homing` (the host cleared the homing bit on a Falcon that drops it).
  void move_to(const JointAngles& theta, bool homing_mode, bool forget_homing);
  [[nodiscard]] std::array<std::int16_t, 3> counts() const;
  [[nodiscard]] std::uint8_t homed_legs() const { return homed_; }

 private:
  [[nodiscard]] long absolute_count(double theta) const;  // counts from the index mark

  MotorSpec spec_;
  std::array<long, 3> offset_{};  // reported = absolute + offset
  JointAngles last_theta_{};
  std::uint8_t homed_ = 0;
};

}  // namespace forcelink::falcon_sim
