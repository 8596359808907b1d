#pragma once
// The perceptual deadband codec of one haptic channel (docs/DATA_REDUCTION.md), after Hinterseer, Hirche,
// Chaudhuri, Steinbach and Buss (IEEE Trans. Signal Processing, 2008): a sample goes on the wire only when it
// leaves the deadband around the last one sent,
//   |x − x_sent| > max(k·|x_sent|, floor),
// with k the Weber fraction (a person does not feel a change smaller than about k of the signal) and floor
// an absolute width near zero, so that noise around 0 N is not sent. The deadband is a ball (a vector
// deadband), not a box per axis: the just-noticeable difference is a fraction of the force's magnitude, and a
// ball does not depend on the frame's axes (a box sends a whole vector each time a near-zero component
// wiggles by k of itself). The receiver holds the last value (zero-order hold).
//
// Liveness is separate from data: a tick that sends no sample sends a keep-alive once `keepalive_ticks` have
// passed without any frame, so the peer's watchdog hears from a live sender at a known rate and from a dead
// one not at all. Decisions count ticks only (no clock): lockstep, in-process studies and the real-time
// loops make the same decisions for the same samples. No I/O.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "common/config/schema.hpp"
#include "common/types.hpp"

namespace forcelink {

/// `deadband:` of either daemon: one channel's codec. Off (every tick a sample, as before) while k is 0.
struct DeadbandConfig {
  double k = 0;            ///< the relative threshold (Weber fraction), 0.10 = 10 %; 0: off
  double floor = 0.02;     ///< the absolute threshold near zero, in the channel's unit (N; N·m on an arm)
  double keepalive_ms = 10;  ///< the longest a sender stays silent: a keep-alive after this long [ms]

  template <class V>
  void visit(V& v) {
    using namespace config;
    v.number("k", k, between(0, 1),
             "relative deadband: a sample is sent when it changes by more than k of the last one sent "
             "(0.1 = 10 %); 0: off, a sample every tick");
    v.number("floor", floor, non_negative(1e3),
             "absolute deadband near zero, in the channel's unit [N; N*m for an arm]");
    v.number("keepalive_ms", keepalive_ms, between(0.1, 1000),
             "a keep-alive after this long without a frame [ms]; keep it well under the peer's watchdog");
  }
  [[nodiscard]] bool on() const { return k > 0; }
  /// The rule of a keep-alive interval against a watchdog_ms [ms] ("" when it holds): each daemon checks
  /// its own at load, and the master the slave's (its Welcome) against its own watchdog, which waits both
  /// sides' intervals longer with the deadbands (docs/DATA_REDUCTION.md, "The master's watchdog").
  [[nodiscard]] std::string keepalive_problem(double watchdog_ms) const {
    return !on() || keepalive_ms < watchdog_ms
               ? ""
               : "must be shorter than watchdog_ms: a watchdog waits, or trips on, a silence this long";
  }
  /// The keep-alive interval in ticks of a loop at `rate_hz` (at least 1).
  [[nodiscard]] std::uint32_t keepalive_ticks(double rate_hz) const {
    return static_cast<std::uint32_t>(std::max(1.0, std::floor(keepalive_ms * 1e-3 * rate_hz)));
  }
};

class PerceptualDeadband {
 public:
  enum class Send { kSample, kKeepAlive, kNothing };

  PerceptualDeadband(const DeadbandConfig& c, std::uint32_t keepalive_ticks)
      : k_(c.on() ? c.k : 0), floor_(c.on() ? c.floor : 0), keepalive_ticks_(std::max<std::uint32_t>(1, keepalive_ticks)),
        on_(c.on()) {}

  /// The sender, once per tick: what this tick's sample `x` makes it send. `state_changed`: something the
  /// receiver must learn at once changed (a flag: contact, engagement, the watchdog's zeroing), which sends
  /// the sample whatever x does. Off, every tick is a sample.
  Send offer(const Vec3& x, bool state_changed = false) noexcept {
    ++ticks_;
    const bool first = samples_ == 0;
    if (!on_ || first || state_changed || leaves(x)) {
      sent_ = x;
      ++samples_;
      silent_ = 0;
      held_ticks_ = 0;
      return Send::kSample;
    }
    ++held_ticks_;
    if (++silent_ >= keepalive_ticks_) {
      silent_ = 0;
      ++keepalives_;
      return Send::kKeepAlive;
    }
    return Send::kNothing;
  }

  /// True when x is outside the deadband around the last sample sent (not finite: always).
  [[nodiscard]] bool leaves(const Vec3& x) const noexcept {
    const double change = (x - sent_).norm();
    if (!std::isfinite(change)) return true;
    return change > std::max(k_ * sent_.norm(), floor_);
  }

  [[nodiscard]] const Vec3& last_sent() const noexcept { return sent_; }
  /// Ticks since the receiver's held value was sent: its age in the sender's ticks.
  [[nodiscard]] std::uint32_t held_ticks() const noexcept { return held_ticks_; }
  [[nodiscard]] std::uint64_t ticks() const noexcept { return ticks_; }
  [[nodiscard]] std::uint64_t samples() const noexcept { return samples_; }
  [[nodiscard]] std::uint64_t keepalives() const noexcept { return keepalives_; }
  /// Frames this channel put on the wire: samples and keep-alives.
  [[nodiscard]] std::uint64_t frames() const noexcept { return samples_ + keepalives_; }
  [[nodiscard]] bool on() const noexcept { return on_; }

 private:
  double k_, floor_;
  std::uint32_t keepalive_ticks_;
  bool on_;
  Vec3 sent_ = Vec3::Zero();
  std::uint32_t silent_ = 0, held_ticks_ = 0;
  std::uint64_t ticks_ = 0, samples_ = 0, keepalives_ = 0;
};

}  // namespace forcelink
