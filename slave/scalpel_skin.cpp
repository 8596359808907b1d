#include "slave/scalpel_skin.hpp"

#include <algorithm>
#include <cmath>

#include "common/model/contact_substep.hpp"

namespace forcelink::slave {

ScalpelSkin::ScalpelSkin(const ScalpelSkinParams& p) : p_(p) {
  // The one substep rule (common/model/substep_rule.hpp). With ω·h ≤ 0.1 it also keeps the sampled skin
  // passive: Colgate's condition for a sampled spring-damper is c_e > k_e·h/2, and the spring's energy leak
  // k_e·h/2 stays small against the default c_e (docs/MODELS.md, "Integrator").
  h_limit_ =
      substep_limit(p.skin_stiffness_npm, p.free_damping_nspm + p.skin_damping_nspm + p.cutting_damping_nspm,
                    p.mass_kg, p.max_substep_s);
  state_.position = p.initial_position_m;
  state_.env_force = skin_force(state_.position, state_.velocity);
  state_.in_contact = state_.position.x() < 0;
  state_.depth = std::max(0.0, -state_.position.x());
}

Vec3 ScalpelSkin::skin_force(const Vec3& x, const Vec3& v) const noexcept {
  return x.x() < 0 ? skin_law(x, v) : Vec3::Zero();
}

Vec3 ScalpelSkin::skin_law(const Vec3& x, const Vec3& v) const noexcept {
  // Eq. 6 without its m_s·ẍ term (that inertia is already the scalpel's own, eq. 3). The skin may only push
  // the scalpel out (−F_e,x ≥ 0): leaving at speed, k_e·x + c_e·ẋ turns positive and would make the skin
  // pull — sticky skin that does not exist — so the normal force is clamped at zero.
  const double normal = std::min(0.0, p_.skin_stiffness_npm * x.x() + p_.skin_damping_nspm * v.x());
  return {normal, p_.cutting_damping_nspm * v.y(), p_.cutting_damping_nspm * v.z()};
}

int ScalpelSkin::substeps_for(double dt) const noexcept {
  return substep_count(dt, h_limit_);
}

namespace {
struct Motion {
  Vec3 x, v;
  double absorbed_j;  // work of the scalpel on the skin
};
}  // namespace

const EnvState& ScalpelSkin::step(const Vec3& demand, double dt) noexcept {
  const int n = substeps_for(dt);
  const double h = dt / n;
  // Semi-implicit Euler under one side's law: velocity first, then position with the new velocity.
  const auto piece = [&](Motion m, double step, bool in_skin) {
    const Vec3 fe = in_skin ? skin_law(m.x, m.v) : Vec3::Zero();
    m.v += step * (demand - p_.free_damping_nspm * m.v - fe) / p_.mass_kg;  // eq. 4
    const Vec3 dx = step * m.v;
    m.absorbed_j += fe.dot(dx);
    m.x += dx;
    return m;
  };
  const auto gap = [](const Motion& m) { return m.x.x(); };  // the skin is x < 0
  Motion m{state_.position, state_.velocity, absorbed_j_};
  for (int i = 0; i < n; ++i) m = contact_substep(m, h, piece, gap);
  absorbed_j_ = m.absorbed_j;
  state_.position = m.x;
  state_.velocity = m.v;
  state_.env_force = skin_force(m.x, m.v);
  state_.in_contact = m.x.x() < 0;
  state_.depth = std::max(0.0, -m.x.x());
  return state_;
}

ParameterList ScalpelSkin::parameters() const {
  ParameterList list = config::collect_numbers(p_);  // the config's keys, declared once in visit()
  list.emplace_back("substep_s", h_limit_);
  return list;
}

std::unique_ptr<Environment> ScalpelSkin::fresh() const {
  return std::make_unique<ScalpelSkin>(p_);
}

}  // namespace forcelink::slave
