#include "slave/slave_core.hpp"

#include <algorithm>
#include <cmath>

#include "common/model/coupling.hpp"
#include "common/trial/link_welcome.hpp"
#include "common/types.hpp"

namespace forcelink::slave {

namespace {
bool carried_by_the_wire(const Vec3& v) {
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= protocol::kMaxMagnitude;
}
}  // namespace

ParameterList welcome_parameters(const Environment& env, const DemandRules& rules, double demand_window_s) {
  ParameterList list = env.parameters();
  LinkWelcome link;
  if (rules.coupling.at_slave)
    link.coupling_stiffness = rules.coupling.stiffness, link.coupling_damping = rules.coupling.damping;
  if (rules.passivity == PassivityMode::kTdpa) link.passivity_tdpa = 1.0;
  if (demand_window_s > 0) link.demand_window_s = demand_window_s;
  link.set_feedback_deadband(rules.deadband);
  link.max_demand = rules.max_demand;
  const ParameterList more = link.encode();
  list.insert(list.end(), more.begin(), more.end());
  return list;
}

SlaveCore::SlaveCore(std::unique_ptr<Environment> env, const DemandRules& rules)
    : env_(std::move(env)), hardware_(as_hardware(*env_)), rules_(rules) {}

Vec3 SlaveCore::coupling_torque(const protocol::ForceDemand& demand) const noexcept {
  // While the master's controller is not engaged (aligning, disabled, its watchdog tripped) the slave arm is
  // free, as with the coupling closed on the master. A master of 1.6 says so; an older one sends exactly zero
  // F_s then, which is all it says (protocol/messages.hpp, ForceDemand::engaged).
  if (!demand.engaged.value_or(demand.force_n != protocol::Vec3{})) return Vec3::Zero();
  const SlaveCoupling& c = rules_.coupling;
  const EnvState& now = env_->state();  // this tick's slave state: no network delay in the slave's loop
  const Vec3 f = coupling_force({c.stiffness, c.damping}, to_vec(demand.master_position_m),
                                to_vec(demand.master_velocity_mps), now.position, now.velocity);
  return f.allFinite() ? f : Vec3::Zero();  // finite terms on the wire can still sum past a double
}

protocol::EnvFeedback SlaveCore::step(const protocol::ForceDemand& demand, bool zeroed,
                                      std::uint32_t sequence, std::uint64_t timestamp_ns,
                                      double dt) noexcept {
  env_->sense(dt);  // hardware reads here: the demand below comes from the state just read
  Vec3 f = Vec3::Zero();
  // A master that says it is not engaged renders nothing and asks for nothing, whatever F_s carries.
  if (!zeroed && !faulted_ && demand.engaged.value_or(true))
    f = rules_.coupling.at_slave ? coupling_torque(demand) : to_vec(demand.force_n);
  if (cap_magnitude(f, rules_.max_demand)) ++clamped_;
  // The channels' slave ends. A W_in smaller than the last is a new master (its observer starts at 0): the
  // channels start afresh with it.
  if (demand.energy_in_j < master_energy_in_) forward_ = {}, backward_ = {};
  master_energy_in_ = demand.energy_in_j;
  const Vec3 v_s = env_->state().velocity;  // at the start of the tick, as the controller acts on it
  f = forward_.output(f, v_s, demand.energy_in_j, dt, rules_.passivity == PassivityMode::kTdpa);
  const EnvState& s = env_->step(f, dt);
  if (rules_.coupling.at_slave)
    backward_.add(-f, v_s, dt);  // the whole link: the arm puts energy in where it moves against τ_s
  else
    backward_.add(-s.env_force, to_vec(demand.master_velocity_mps), dt);  // the F_e channel
  ++tick_;
  protocol::EnvFeedback fb;
  fb.slave_tick = tick_;
  fb.echo_sequence = sequence;
  fb.echo_timestamp_ns = timestamp_ns;
  fb.demand_zeroed = zeroed;
  fb.energy_in_j = backward_.energy();
  fb.energy_out_j = forward_.energy();
  fb.passivity_ticks = static_cast<std::uint32_t>(std::min<std::uint64_t>(forward_.active_ticks(), 0xFFFFFFFFu));
  // The finiteness guard: a model that diverged (or a sensor that broke) must not reach the wire, where a
  // NaN or a value beyond ±kMaxMagnitude is a protocol error that would drop the link. Its feedback says
  // "fault", carries zeros, and the demand stays at zero until the state is back within bounds. A hardware
  // environment's fault is the same to the wire, and it lasts.
  faulted_ = (hardware_ && hardware_->fault()) || !(carried_by_the_wire(s.env_force) && carried_by_the_wire(s.position) &&
                                carried_by_the_wire(s.velocity) && std::isfinite(s.depth) &&
                                std::fabs(s.depth) <= protocol::kMaxMagnitude);
  if (faulted_) {
    ++faults_;
    fb.model_fault = true;
    return fb;
  }
  fb.env_force_n = to_wire(s.env_force);
  fb.slave_position_m = to_wire(s.position);
  fb.slave_velocity_mps = to_wire(s.velocity);
  fb.in_contact = s.in_contact;
  fb.depth_m = s.depth;
  if (s.in_contact && s.contact_obstacle >= 0 && s.contact_obstacle < protocol::kNoObstacle &&
      carried_by_the_wire(s.contact_point)) {
    fb.contact_obstacle = static_cast<std::uint16_t>(s.contact_obstacle);
    fb.contact_point_m = to_wire(s.contact_point);
  }
  return fb;
}

}  // namespace forcelink::slave
