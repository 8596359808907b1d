#include "master/mapping.hpp"

namespace forcelink::master {

Mapping::Mapping(const MappingConfig& c) : c_(c), kind_(c.kind) {}

Vec3 Mapping::demand(const Vec3& p, const Vec3& v, const protocol::EnvFeedback& fb) const noexcept {
  switch (kind_) {
    case MappingKind::kPositionForce:
      return c_.stiffness_npm * p;  // eq. 1
    case MappingKind::kVelocityForce:
      return c_.damping_nspm * v;  // eq. 5
    case MappingKind::kCoupling:
      return c_.coupling_stiffness.cwiseProduct(p - to_vec(fb.slave_position_m)) +
             c_.coupling_damping.cwiseProduct(v - to_vec(fb.slave_velocity_mps));
  }
  return Vec3::Zero();
}

Vec3 Mapping::operator_force(const Vec3& demand, const protocol::EnvFeedback& fb) const noexcept {
  if (kind_ == MappingKind::kCoupling) return demand;
  return demand + to_vec(fb.env_force_n);  // eq. 2
}

}  // namespace forcelink::master
