#pragma once
#include <Eigen/Core>

#include "protocol/messages.hpp"

namespace forcelink {

using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;

inline Vec3 to_vec(const protocol::Vec3& a) {
  return {a[0], a[1], a[2]};
}
inline protocol::Vec3 to_wire(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

/// Caps |v| at `max`, keeping the direction; true when it had to (the slave's demand limit, the device's
/// force limit).
inline bool cap_magnitude(Vec3& v, double max) noexcept {
  const double norm = v.norm();
  if (!(norm > max)) return false;
  v *= max / norm;
  return true;
}

}  // namespace forcelink
