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
  ParameterList list = config::collect_numbers(arm_.params());  // the config's keys, declared once
  list.emplace_back("substep_s", arm_.substep());
  return list;
}

std::unique_ptr<Environment> Arm1Dof::fresh() const {
  return std::make_unique<Arm1Dof>(arm_.params());
}

}  // namespace forcelink::slave
