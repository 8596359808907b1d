#include "master/master_controller.hpp"

namespace forcelink::master {

MasterController::MasterController(const MappingConfig& mapping, const DeviceLimits& limits)
    : mapping_(mapping), limits_(limits), velocity_(mapping.velocity_cutoff_hz) {}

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
  Vec3 fm = Vec3::Zero();
  if (engagement_ == Engagement::kEnabled) {
    out.demand.force_n = to_wire(candidate);
    fm = mapping_.operator_force(candidate, feedback);
  }
  if (cap_magnitude(fm, limits_.max_force_n)) {
    out.saturated = true;
    ++saturations_;
  }
  out.operator_force = fm;
  out.render_force = -fm;
  return out;
}

}  // namespace forcelink::master
