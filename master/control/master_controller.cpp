#include "master/control/master_controller.hpp"

namespace forcelink::master {

MasterController::MasterController(const MappingConfig& mapping, const DeviceLimits& limits,
                                   PassivityMode passivity, std::optional<EnergyPorts> ports)
    : mapping_(mapping),
      limits_(limits),
      velocity_(mapping.velocity_cutoff_hz),
      passivity_(passivity),
      ports_(ports.value_or(mapping.kind == MappingKind::kCoupling ? EnergyPorts::kCouplingLink
                                                                   : EnergyPorts::kForceChannels)) {}

MasterTick MasterController::step(const HandleState& handle, const protocol::EnvFeedback& feedback,
                                  bool link_ok, double dt) noexcept {
  const Vec3& estimate = velocity_.update(handle.position, dt);
  const Vec3 v = handle.velocity_measured ? handle.velocity : estimate;
  // The passivity ports observe the power the handle actually exchanges: its measured velocity, or its
  // unfiltered travel over the tick — the mapping's filtered v lags and would hide energy (issue 38).
  const Vec3 port_v = handle.velocity_measured ? handle.velocity : velocity_.difference();

  const StageForces mapped = map_handle(mapping_, handle.position, v, feedback);
  const EngagementStep engagement = next_engagement(
      engagement_, {link_ok, handle.ready, mapped.demand.norm() < mapping_.config().engage_below});
  engagement_ = engagement.state;
  watchdog_trips_ += engagement.tripped ? 1 : 0;
  engagements_ += engagement.engaged ? 1 : 0;
  const bool enabled = engagement_ == Engagement::kEnabled;
  StageForces forces = engaged_forces(mapped, engagement_);

  MasterTick out;
  out.engagement = engagement_;
  out.demand.master_position_m = to_wire(mapping_.to_slave(handle.position));  // what the slave couples to
  // With a force mapping the slave uses v_m only as the backward channel's input port, which must see the
  // velocity this side's output port sees, or the channel is not lossless without delay; the coupling's
  // damper takes the filtered rate.
  const bool coupling = mapping_.kind() == MappingKind::kCoupling;
  out.demand.master_velocity_mps = to_wire(mapping_.rate_to_slave(coupling ? v : port_v));
  out.demand.force_n = to_wire(forces.demand);
  out.demand.engaged = enabled;
  // A W_in of the slave's smaller than the last is a new slave process: the channels start afresh with it.
  if (feedback.energy_in_j < energy_.backward_in) link_ = {};
  const bool tdpa = passivity_ == PassivityMode::kTdpa;
  if (ports_ == EnergyPorts::kForceChannels)
    out.demand.energy_in_j = channel_passivity(link_, forces, enabled, feedback, port_v, dt, tdpa);
  out.saturated = saturate(forces, limits_.max_force_n);
  saturations_ += out.saturated ? 1 : 0;
  if (ports_ == EnergyPorts::kCouplingLink)
    out.demand.energy_in_j = link_passivity(link_, forces, feedback, port_v, dt, tdpa);

  out.passivity_alpha = link_.backward.alpha();
  energy_ = {link_.forward.energy(), feedback.energy_out_j, feedback.energy_in_j, link_.backward.energy(),
             ports_ != EnergyPorts::kUnobserved};
  out.energy = energy_;
  out.operator_force = forces.operator_force;
  out.render_force = -forces.operator_force;
  return out;
}

}  // namespace forcelink::master
