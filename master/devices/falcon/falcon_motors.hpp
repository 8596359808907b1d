#pragma once
// From encoder counts to joint angles and from joint torques to motor commands (docs/DEVICES.md,
// "Motors"). Each motor turns a capstan on the arm's drum: an encoder wheel of 320 slots read in
// quadrature gives 1280 counts per motor turn, the drum turns shaft/drum diameters as far.
#include <cmath>
#include <cstdint>
#include <numbers>

#include "common/config/schema.hpp"
#include "master/devices/falcon/falcon_kinematics.hpp"

namespace forcelink::master::falcon {

struct FalconMotors {
  double counts_per_revolution = 1280;  ///< 320 encoder slots × 4 (quadrature)
  double shaft_diameter_m = 0.01425;    ///< the motor's capstan
  double drum_diameter_m = 0.110;       ///< the arm's drum the cable runs on
  double theta_at_zero_deg = 35;        ///< θ1 when the count is 0 (the homing index)
  double command_per_nm = 10000;        ///< firmware command per N·m of joint torque
  double command_sign = -1;             ///< a positive joint torque is a negative command
  double max_joint_torque_nm = 0.6;     ///< the motors' limit at the joint; larger demands are scaled down
  /// The force calibration (docs/DEVICES.md, "Force calibration"): joint torques are multiplied by it
  /// before the limit and the command, so that the force felt is the force asked for. 1: uncalibrated.
  double force_scale = 1.0;

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("counts_per_revolution", counts_per_revolution, positive(1e6), "encoder counts per motor turn");
    v.number("shaft_diameter_m", shaft_diameter_m, positive(1), "motor capstan diameter [m]");
    v.number("drum_diameter_m", drum_diameter_m, positive(1), "arm drum diameter [m]");
    v.number("theta_at_zero_deg", theta_at_zero_deg, between(-180, 180), "joint angle at count 0 [deg]");
    v.number("command_per_nm", command_per_nm, positive(1e6), "firmware command per joint N*m");
    v.number("command_sign", command_sign, between(-1, 1),
             "sign of the command for a positive torque (+1/-1)");
    v.require(command_sign == 1 || command_sign == -1 ? "" : "must be +1 or -1", "command_sign");
    v.number("max_joint_torque_nm", max_joint_torque_nm, positive(10), "motor limit at the joint [N*m]");
    v.number("force_scale", force_scale, between(0.2, 5),
             "force calibration: asked / measured force at the centre (docs/DEVICES.md; 1: uncalibrated)");
  }

  [[nodiscard]] double radians_per_count() const {
    return 2 * std::numbers::pi / counts_per_revolution * shaft_diameter_m / drum_diameter_m;
  }
  [[nodiscard]] double angle(std::int16_t count) const {
    return theta_at_zero_deg * std::numbers::pi / 180 + count * radians_per_count();
  }
  [[nodiscard]] Joints angles(const std::array<std::int16_t, 3>& counts) const {
    return {angle(counts[0]), angle(counts[1]), angle(counts[2])};
  }
  /// Scales τ down uniformly (its direction, hence the force's, kept) until no joint exceeds the limit;
  /// true when it had to.
  bool saturate(Joints& tau) const {
    const double worst = tau.cwiseAbs().maxCoeff();
    if (!(worst > max_joint_torque_nm)) return false;
    tau *= max_joint_torque_nm / worst;
    return true;
  }
  [[nodiscard]] std::int16_t command(double tau_nm) const {
    const double c = std::round(command_sign * command_per_nm * tau_nm);
    return static_cast<std::int16_t>(std::clamp(c, -32767.0, 32767.0));
  }
  /// The joint torque a command asks for (the simulated Falcon's motors).
  [[nodiscard]] double torque(std::int16_t command) const {
    return command / (command_sign * command_per_nm);
  }
};

}  // namespace forcelink::master::falcon
