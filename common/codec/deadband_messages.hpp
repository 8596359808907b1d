#pragma once
// The perceptual deadband (common/codec/perceptual_deadband.hpp) applied to forcelink's two stream messages,
// one sender and one receiver's hold per direction (docs/DATA_REDUCTION.md). The deadbanded channel is the
// one the receiver renders or applies: F_s of the ForceDemand (for the force mappings F_s = K·p_m or B·v_m,
// so this is the deadband of the position or velocity channel, scaled), F_e of the EnvFeedback. A change of
// a flag (engagement; contact, the watchdog's zeroing, a model fault) sends a sample at once. The rest
// (positions, velocities, the passivity energies, ticks and echoes) rides on every frame, keep-alives too, so
// the receiver's copy of it is never older than the keep-alive interval. Used by the real-time link of both
// daemons and by the lockstep DeadbandLink alike, so that all make the same decisions. No I/O.
#include "common/codec/perceptual_deadband.hpp"
#include "protocol/messages.hpp"

namespace forcelink {

inline Vec3 deadband_channel(const protocol::ForceDemand& d) { return to_vec(d.force_n); }
inline Vec3 deadband_channel(const protocol::EnvFeedback& f) { return to_vec(f.env_force_n); }

inline bool flags_differ(const protocol::ForceDemand& a, const protocol::ForceDemand& b) {
  return a.engaged != b.engaged;
}
inline bool flags_differ(const protocol::EnvFeedback& a, const protocol::EnvFeedback& b) {
  return a.in_contact != b.in_contact || a.demand_zeroed != b.demand_zeroed || a.model_fault != b.model_fault ||
         a.contact_obstacle != b.contact_obstacle;
}

inline protocol::KeepAlive keep_alive_of(const protocol::ForceDemand& d, std::uint32_t held_ticks) {
  protocol::KeepAlive k;
  k.position_m = d.master_position_m;
  k.velocity_mps = d.master_velocity_mps;
  k.energy_in_j = d.energy_in_j;
  k.held_ticks = held_ticks;
  return k;
}
inline protocol::KeepAlive keep_alive_of(const protocol::EnvFeedback& f, std::uint32_t held_ticks) {
  protocol::KeepAlive k;
  k.position_m = f.slave_position_m;
  k.velocity_mps = f.slave_velocity_mps;
  k.energy_in_j = f.energy_in_j;
  k.energy_out_j = f.energy_out_j;
  k.slave_tick = f.slave_tick;
  k.echo_sequence = f.echo_sequence;
  k.echo_timestamp_ns = f.echo_timestamp_ns;
  k.held_ticks = held_ticks;
  k.passivity_ticks = f.passivity_ticks;
  return k;
}

/// The receiver's zero-order hold: the held sample's deadbanded channel and flags stay, the rest is the
/// keep-alive's.
inline void hold_with(protocol::ForceDemand& held, const protocol::KeepAlive& k) {
  held.master_position_m = k.position_m;
  held.master_velocity_mps = k.velocity_mps;
  held.energy_in_j = k.energy_in_j;
}
inline void hold_with(protocol::EnvFeedback& held, const protocol::KeepAlive& k) {
  held.slave_position_m = k.position_m;
  held.slave_velocity_mps = k.velocity_mps;
  held.energy_in_j = k.energy_in_j;
  held.energy_out_j = k.energy_out_j;
  held.slave_tick = k.slave_tick;
  held.echo_sequence = k.echo_sequence;
  held.echo_timestamp_ns = k.echo_timestamp_ns;
  held.passivity_ticks = k.passivity_ticks;
  held.demand_wait_ns = protocol::kNoDemandWait;  // a keep-alive applies no new demand
}

/// One direction's sender: what each tick's message becomes on the wire.
template <class Message>
class DeadbandSender {
 public:
  using Send = PerceptualDeadband::Send;
  DeadbandSender(const DeadbandConfig& c, double rate_hz) : codec_(c, c.keepalive_ticks(rate_hz)) {}

  /// This tick's message: a sample (send `m` itself), a keep-alive (send keep_alive(m)) or nothing.
  Send offer(const Message& m) noexcept {
    const bool changed = codec_.samples() > 0 && flags_differ(m, last_);
    const Send s = codec_.offer(deadband_channel(m), changed);
    if (s == Send::kSample) last_ = m;
    return s;
  }
  [[nodiscard]] protocol::KeepAlive keep_alive(const Message& m) const noexcept {
    return keep_alive_of(m, codec_.held_ticks());
  }
  [[nodiscard]] const PerceptualDeadband& codec() const noexcept { return codec_; }

 private:
  PerceptualDeadband codec_;
  Message last_{};
};

}  // namespace forcelink
