#pragma once
// A potentiometer's two-point calibration, θ = rad_per_volt·V + angle_offset_rad, from the mean input
// voltage read with the arm held at two known angles (forcelink-daq calibrate; docs/DEVICES.md).
#include <cmath>
#include <string>

#include "common/error.hpp"

namespace forcelink::daq {

struct AngleCalibration {
  double rad_per_volt = 0.0;
  double angle_offset_rad = 0.0;
};

/// From angle a [rad] read as va [V] and angle b as vb. Throws ConfigError when the angles are the same or
/// the two readings are closer than `resolution_v` (the arm did not move, or the wiper is not connected).
inline AngleCalibration two_point_calibration(double a, double va, double b, double vb, double resolution_v) {
  if (a == b) throw ConfigError("the two angles are the same: give two different known angles");
  if (!(std::abs(vb - va) >= resolution_v))
    throw ConfigError(
        "the readings at the two angles differ by " + std::to_string(std::abs(vb - va)) +
        " V, under the board's resolution: did the arm move? Is the potentiometer's wiper wired?");
  AngleCalibration c;
  c.rad_per_volt = (b - a) / (vb - va);
  c.angle_offset_rad = a - c.rad_per_volt * va;
  return c;
}

}  // namespace forcelink::daq
