#include "slave/manipulator3.hpp"

namespace forcelink::slave {

Manipulator3Environment::Manipulator3Environment(const Manipulator3Params& p) : arm_(p) {
  publish();
}

const EnvState& Manipulator3Environment::step(const Vec3& demand, double dt) noexcept {
  arm_.step(demand, dt);
  publish();
  return state_;
}

void Manipulator3Environment::publish() noexcept {
  state_.position = arm_.joints();
  state_.velocity = arm_.rates();
  state_.env_force = -arm_.contact_joint_force();
  state_.in_contact = arm_.contact().obstacle >= 0;
  state_.depth = arm_.contact().depth;
}

ParameterList Manipulator3Environment::parameters() const {
  const Manipulator3Params& p = arm_.params();
  ParameterList list = config::collect_numbers(p.geometry);  // what a master or a view draws the arm with
  list.emplace_back("base_inertia_kgm2", p.base_inertia_kgm2);
  list.emplace_back("shoulder_mass_kg", p.shoulder_mass_kg);
  list.emplace_back("shoulder_inertia_kgm2", p.shoulder_inertia_kgm2);
  list.emplace_back("tool_mass_kg", p.tool_mass_kg);
  list.emplace_back("obstacles", static_cast<double>(p.obstacles.size()));  // how many, not where: unknown
  list.emplace_back("substep_s", arm_.substep());
  return list;
}

std::unique_ptr<Environment> Manipulator3Environment::fresh() const {
  return std::make_unique<Manipulator3Environment>(arm_.params());
}

}  // namespace forcelink::slave
