#include "slave/manipulator3.hpp"

#include "common/model/manipulator3_welcome.hpp"

namespace forcelink::slave {

Manipulator3Environment::Manipulator3Environment(const Manipulator3EnvParams& p) : params_(p), arm_(p) {
  publish();
}

const EnvState& Manipulator3Environment::step(const Vec3& demand, double dt) noexcept {
  if (params_.frame == ArmFrame::kJoint) {
    arm_.step(demand, dt);
  } else {
    arm_.step(arm_.kinematics().jacobian(arm_.joints()).transpose() * demand, dt);
  }
  publish();
  return state_;
}

void Manipulator3Environment::publish() noexcept {
  const Vec3& q = arm_.joints();
  if (params_.frame == ArmFrame::kJoint) {
    state_.position = q;
    state_.velocity = arm_.rates();
    state_.env_force = -arm_.contact_joint_force();
  } else {
    state_.position = arm_.kinematics().tip(q);
    state_.velocity = arm_.kinematics().jacobian(q) * arm_.rates();
    state_.env_force = -arm_.contact_force();
  }
  const Manipulator3Contact& c = arm_.contact();
  state_.in_contact = c.obstacle >= 0;
  state_.depth = c.depth;
  state_.contact_obstacle = c.obstacle;
  state_.contact_point = c.point;  // in the base frame, whichever frame the joints are reported in
}

ParameterList Manipulator3Environment::parameters() const {
  Manipulator3Welcome w;  // the keys the readers decode, declared once
  w.geometry = params_.geometry;
  w.base_inertia_kgm2 = params_.base_inertia_kgm2;
  w.shoulder_mass_kg = params_.shoulder_mass_kg;
  w.shoulder_inertia_kgm2 = params_.shoulder_inertia_kgm2;
  w.tool_mass_kg = params_.tool_mass_kg;
  w.cartesian_frame = params_.frame == ArmFrame::kCartesian ? 1.0 : 0.0;
  w.obstacles = static_cast<double>(params_.obstacles.size());
  w.substep_s = arm_.substep();
  return config::collect_numbers(w);
}

std::unique_ptr<Environment> Manipulator3Environment::fresh() const {
  return std::make_unique<Manipulator3Environment>(params_);
}

}  // namespace forcelink::slave
