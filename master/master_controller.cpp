#include "master/master_controller.hpp"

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
  const Vec3 candidate = mapping_.demand(handle.position, v, feedback);

  // Transitions.
  if (!link_ok) {
    if (engagement_ != Engagement::kDisabled) ++watchdog_trips_;
    engagement_ = Engagement::kDisabled;
  } else if (!handle.ready) {
    engagement_ = Engagement::kDisabled;  // not homed, or the enable button let go: re-align afterwards
  } else if (engagement_ == Engagement::kDisabled) {
    engagement_ = Engagement::kAligning;
  }
  if (engagement_ == Engagement::kAligning && candidate.norm() < mapping_.config().engage_below) {
    engagement_ = Engagement::kEnabled;
    ++engagements_;
  }

  MasterTick out;
  out.engagement = engagement_;
  out.demand.master_position_m = to_wire(mapping_.to_slave(handle.position));  // what the slave couples to
  out.demand.master_velocity_mps = to_wire(mapping_.rate_to_slave(v));
  // A W_in of the slave's smaller than the last is a new slave process: the channels start afresh with it.
  if (feedback.energy_in_j < energy_.backward_in) forward_ = {}, backward_ = {};
  const bool enabled = engagement_ == Engagement::kEnabled;
  Vec3 fm = Vec3::Zero(), fs = Vec3::Zero();
  if (enabled) {
    fs = candidate;
    fm = mapping_.operator_force(candidate, feedback);
  }
  out.demand.force_n = to_wire(fs);
  const bool tdpa = passivity_ == PassivityMode::kTdpa;
  if (ports_ == EnergyPorts::kForceChannels) {
    out.demand.energy_in_j = forward_.add(fs, to_vec(feedback.slave_velocity_mps), dt);
    // The handle gets −F_m = −F_s − F_e: the F_e part is the backward channel's output, at v_m.
    const Vec3 channel = enabled ? Vec3(-to_vec(feedback.env_force_n)) : Vec3::Zero();
    const Vec3 out_force = backward_.output(channel, v, feedback.energy_in_j, dt, tdpa);
    if (enabled) fm = fs - out_force;
  }
  if (cap_magnitude(fm, limits_.max_force_n)) {
    out.saturated = true;
    ++saturations_;
  }
  if (ports_ == EnergyPorts::kCouplingLink) {
    // The handle's port of the whole link, with the force as rendered (after the cap): the hand puts in
    // F_m·v_m where it pushes against the coupling, and takes out −F_m·v_m where the coupling pushes it.
    out.demand.energy_in_j = forward_.add(fm, v, dt);
    fm = -backward_.output(-fm, v, feedback.energy_in_j, dt, tdpa);
  }
  out.passivity_alpha = backward_.alpha();
  energy_ = {forward_.energy(), feedback.energy_out_j, feedback.energy_in_j, backward_.energy(),
             ports_ != EnergyPorts::kUnobserved};
  out.energy = energy_;
  out.operator_force = fm;
  out.render_force = -fm;
  return out;
}

}  // namespace forcelink::master
