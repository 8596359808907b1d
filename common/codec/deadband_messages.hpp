#pragma once
// The perceptual deadband (common/codec/perceptual_deadband.hpp) applied to forcelink's two stream messages,
// one sender and one receiver's hold per direction (docs/DATA_REDUCTION.md). The deadbanded channel is the
// one the receiver renders or applies: F_s of the ForceDemand (for the force mappings F_s = K·p_m or B·v_m,
// so this is the deadband of the position or velocity channel, scaled), F_e of the EnvFeedback. A change of
// a flag (engagement; contact, the watchdog's zeroing, a model fault) sends a sample at once. The rest
// (positions, velocities, the passivity energies, ticks and echoes) rides on every frame, keep-alives too, so
// the receiver's copy of it is never older than the keep-alive interval; since protocol 1.8 the keep-alive
// also carries the last sample sent, whole, so a sample whose own frame was replaced before it left (the
// real-time stream's latest-value paths) still arrives within one keep-alive interval. Used by the real-time link of both
// daemons and by the lockstep DeadbandLink alike, so that all make the same decisions. No I/O.
#include <algorithm>
#include <optional>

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

/// What a keep-alive carries of the last sample sent (protocol 1.8): everything the hold keeps.
inline protocol::HeldSample held_sample_of(const protocol::ForceDemand& d) {
  protocol::HeldSample h;
  h.value = d.force_n;
  h.engaged = d.engaged;
  return h;
}
inline protocol::HeldSample held_sample_of(const protocol::EnvFeedback& f) {
  protocol::HeldSample h;
  h.value = f.env_force_n;
  h.in_contact = f.in_contact;
  h.demand_zeroed = f.demand_zeroed;
  h.model_fault = f.model_fault;
  h.depth_m = f.depth_m;
  h.contact_obstacle = f.in_contact ? f.contact_obstacle : protocol::kNoObstacle;  // the wire's rule
  h.contact_point_m = f.contact_point_m;
  return h;
}

/// The receiver's zero-order hold: the held sample's deadbanded channel and flags stay — replaced by the
/// keep-alive's copy of the sample when it carries one (1.8), so that a sample whose own frame was lost is
/// held all the same — and the rest is the keep-alive's.
inline void hold_with(protocol::ForceDemand& held, const protocol::KeepAlive& k) {
  if (k.sample) {
    held.force_n = k.sample->value;
    held.engaged = k.sample->engaged;
  }
  held.master_position_m = k.position_m;
  held.master_velocity_mps = k.velocity_mps;
  held.energy_in_j = k.energy_in_j;
}
inline void hold_with(protocol::EnvFeedback& held, const protocol::KeepAlive& k) {
  if (const auto& h = k.sample) {
    held.env_force_n = h->value;
    held.in_contact = h->in_contact;
    held.demand_zeroed = h->demand_zeroed;
    held.model_fault = h->model_fault;
    held.depth_m = h->depth_m;
    held.contact_obstacle = h->contact_obstacle;
    held.contact_point_m = h->contact_point_m;
  }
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

/// The receiver's side of a keep-alive: hold it onto what is held, or — when nothing is held yet (a first
/// sample whose frame was lost) — start holding the sample it carries (1.8). False when there is nothing to
/// hold: no sample has come, and this keep-alive (of 1.7) carries none.
template <class Message>
bool hold_keep_alive(std::optional<Message>& held, const protocol::KeepAlive& k) {
  if (!held && !k.sample) return false;
  if (!held) held.emplace();
  hold_with(*held, k);
  return true;
}

/// One direction's receiver: the held message, and the held sample's age as the sender's newest frame
/// stated it (0 on a sample, a keep-alive's held ticks) — what the master records as fe_hold_us, the same
/// in real time (its io thread) and lockstep (DeadbandLink), neither counting the frame's transit nor the
/// time since it came. No I/O.
template <class Message>
class DeadbandReceiver {
 public:
  void sample(const Message& m) {
    held_ = m;
    stated_hold_ticks_ = 0;
  }
  /// False when nothing can be held yet (no sample so far, and a keep-alive of 1.7 without one).
  bool keep_alive(const protocol::KeepAlive& k) {
    if (!hold_keep_alive(held_, k)) return false;
    stated_hold_ticks_ = k.held_ticks;
    longest_stated_hold_ticks_ = std::max(longest_stated_hold_ticks_, k.held_ticks);
    return true;
  }
  void reset() {
    held_.reset();
    stated_hold_ticks_ = 0;
  }
  [[nodiscard]] const std::optional<Message>& held() const noexcept { return held_; }
  /// [the sender's ticks] how long before its newest frame the sender sent the sample held here.
  [[nodiscard]] std::uint32_t stated_hold_ticks() const noexcept { return stated_hold_ticks_; }
  [[nodiscard]] std::uint32_t longest_stated_hold_ticks() const noexcept { return longest_stated_hold_ticks_; }

 private:
  std::optional<Message> held_;
  std::uint32_t stated_hold_ticks_ = 0, longest_stated_hold_ticks_ = 0;
};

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
  /// The keep-alive of this tick's message, carrying the last sample sent (encoded for a 1.8 peer only).
  [[nodiscard]] protocol::KeepAlive keep_alive(const Message& m) const noexcept {
    protocol::KeepAlive k = keep_alive_of(m, codec_.held_ticks());
    k.sample = held_sample_of(last_);
    return k;
  }
  [[nodiscard]] const PerceptualDeadband& codec() const noexcept { return codec_; }

 private:
  PerceptualDeadband codec_;
  Message last_{};
};

}  // namespace forcelink
