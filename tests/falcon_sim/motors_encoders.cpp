#include "tests/falcon_sim/motors_encoders.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace forcelink::falcon_sim {

JointTorques MotorsEncoders::torques(const HostCommand& c) const {
  JointTorques tau{};
  for (std::size_t i = 0; i < 3; ++i)
    tau[i] = std::clamp(asked_torque(c.motor[i]), -spec_.torque_limit_nm, spec_.torque_limit_nm);
  return tau;
}

long MotorsEncoders::absolute_count(double theta) const {
  // An arm turn is drum/shaft motor turns, each 4 counts a slot: counts per radian of arm angle.
  const double per_rad =
      4 * spec_.slots_per_revolution * (spec_.drum_diameter_m / spec_.shaft_diameter_m) / (2 * std::numbers::pi);
  // The index mark sits in the middle of count 0: a count covers the half steps either side of it.
  return std::lround((theta - spec_.index_angle_rad) * per_rad);
}

void MotorsEncoders::start_counting(const JointAngles& theta) {
  for (std::size_t i = 0; i < 3; ++i) offset_[i] = -absolute_count(theta[i]);
  last_theta_ = theta;
  homed_ = 0;
}

void MotorsEncoders::move_to(const JointAngles& theta, bool homing_mode, bool forget_homing) {
  if (forget_homing) homed_ = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    const bool passed_index =
        (last_theta_[i] - spec_.index_angle_rad) * (theta[i] - spec_.index_angle_rad) <= 0.0;
    if (homing_mode && passed_index && last_theta_[i] != theta[i]) {
      offset_[i] = 0;
      homed_ = static_cast<std::uint8_t>(homed_ | (1u << i));
    }
  }
  last_theta_ = theta;
}

std::array<std::int16_t, 3> MotorsEncoders::counts() const {
  std::array<std::int16_t, 3> out{};
  for (std::size_t i = 0; i < 3; ++i)  // the firmware's counter is 16 bits: it wraps
    out[i] = static_cast<std::int16_t>(static_cast<std::uint16_t>(absolute_count(last_theta_[i]) + offset_[i]));
  return out;
}

}  // namespace forcelink::falcon_sim
