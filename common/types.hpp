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

}  // namespace forcelink
