#include "slave/arm1dof.hpp"

namespace forcelink::slave {

Arm1Dof::Arm1Dof(const RotaryArmParams& p) : arm_(p) {
  publish();
}

const EnvState& Arm1Dof::step(const Vec3& demand, double dt) noexcept {
  arm_.step(demand.x(), dt);
  publish();
  return state_;
}

void Arm1Dof::publish() noexcept {
  const double wall = arm_.params().wall_angle_rad;
  state_.position = {arm_.angle(), 0, 0};
  state_.velocity = {arm_.rate(), 0, 0};
  state_.env_force = {arm_.wall_torque(arm_.angle(), arm_.rate()), 0, 0};
  state_.in_contact = arm_.params().wall_stiffness_nmprad > 0 && arm_.angle() > wall;
  state_.depth = state_.in_contact ? arm_.angle() - wall : 0.0;
}

ParameterList Arm1Dof::parameters() const {
  const auto& p = arm_.params();
  return {{"inertia_kgm2", p.inertia_kgm2},
          {"friction_nms", p.friction_nms},
          {"wall_stiffness_nmprad", p.wall_stiffness_nmprad},
          {"wall_damping_nms", p.wall_damping_nms},
          {"wall_angle_rad", p.wall_angle_rad},
          {"substep_s", arm_.substep()}};
}

std::unique_ptr<Environment> Arm1Dof::fresh() const {
  return std::make_unique<Arm1Dof>(arm_.params());
}

}  // namespace forcelink::slave
