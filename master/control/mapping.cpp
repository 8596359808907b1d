#include "master/control/mapping.hpp"

#include "common/model/coupling.hpp"

namespace forcelink::master {

std::optional<Eigen::Matrix3d> HandleWorkspace::parse_axes(const std::string& text) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Zero();
  int row = 0;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == ' ' || text[i] == ',') {
      ++i;
      continue;
    }
    double sign = 1.0;
    if (text[i] == '-' || text[i] == '+') sign = text[i++] == '-' ? -1.0 : 1.0;
    if (i >= text.size() || text[i] < 'x' || text[i] > 'z' || row > 2) return std::nullopt;
    r(row++, text[i++] - 'x') = sign;
  }
  // A signed permutation: three rows, each handle axis used once.
  if (row != 3 || (r.cwiseAbs().colwise().sum().array() != 1.0).any()) return std::nullopt;
  return r;
}

Mapping::Mapping(const MappingConfig& c)
    : c_(c),
      kind_(c.kind),
      rotation_(c.kind == MappingKind::kCoupling ? c.workspace.rotation() : Eigen::Matrix3d::Identity()),
      origin_(c.kind == MappingKind::kCoupling ? c.workspace.origin_m : Vec3::Zero()),
      scale_(c.kind == MappingKind::kCoupling ? c.workspace.scale : 1.0) {}

Vec3 Mapping::to_slave(const Vec3& p) const noexcept {
  return origin_ + scale_ * (rotation_ * p);
}
Vec3 Mapping::rate_to_slave(const Vec3& v) const noexcept {
  return scale_ * (rotation_ * v);
}
Vec3 Mapping::from_slave(const Vec3& x) const noexcept {
  return rotation_.transpose() * (x - origin_) / scale_;
}

Vec3 Mapping::demand(const Vec3& p, const Vec3& v, const protocol::EnvFeedback& fb) const noexcept {
  switch (kind_) {
    case MappingKind::kPositionForce:
      return c_.stiffness_npm * p;  // eq. 1
    case MappingKind::kVelocityForce:
      return c_.damping_nspm * v;  // eq. 5
    case MappingKind::kCoupling:
      return coupling_force({c_.coupling_stiffness, c_.coupling_damping}, to_slave(p), rate_to_slave(v),
                            to_vec(fb.slave_position_m), to_vec(fb.slave_velocity_mps));
  }
  return Vec3::Zero();
}

Vec3 Mapping::operator_force(const Vec3& demand, const protocol::EnvFeedback& fb) const noexcept {
  if (kind_ == MappingKind::kCoupling) return rotation_.transpose() * demand;  // in the handle's axes
  return demand + to_vec(fb.env_force_n);                                      // eq. 2
}

}  // namespace forcelink::master
