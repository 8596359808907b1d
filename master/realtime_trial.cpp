#include "master/realtime_trial.hpp"

#include <limits>

#include "common/rt/clock.hpp"
#include "common/rt/fixed_rate_loop.hpp"

namespace forcelink::master {

namespace {
/// The age of feedback that answers no demand yet: never fresh.
constexpr std::uint64_t kNoAge = std::numeric_limits<std::uint64_t>::max();
}  // namespace

std::uint64_t feedback_age_ns(const protocol::EnvFeedback& fb, std::uint64_t now_ns) noexcept {
  if (fb.echo_timestamp_ns == 0 || fb.echo_timestamp_ns > now_ns) return kNoAge;
  return now_ns - fb.echo_timestamp_ns;
}

TrialSummary run_realtime(RealtimeLink& link, TrialParts& parts, const TrialOptions& options,
                          const RealtimeOptions& realtime) {
  TrialSummary summary;
  const auto watchdog_ns = saturating_u64(realtime.watchdog_ms * 1e6);
  TrialRunner runner(parts, options, saturating_u64(options.max_duration_s * realtime.rate_hz));
  LinkSample sample;
  std::uint64_t last_echo = 0;
  std::uint64_t last_k = 0;
  FixedRateLoop loop(
      realtime.rate_hz,
      [&](std::uint64_t k, double dt) {
        bool fresh = false;
        const RealtimeLink::Feedback& f = link.feedback(&fresh);
        const std::uint64_t age = f.valid ? feedback_age_ns(f.message, monotonic_ns()) : kNoAge;
        // A fault-flagged feedback is no data (its quantities are zeros), however young.
        sample.ok = f.valid && !f.message.model_fault && age <= watchdog_ns;
        if (fresh && f.valid && f.message.echo_timestamp_ns != 0 &&
            f.message.echo_timestamp_ns != last_echo) {
          last_echo = f.message.echo_timestamp_ns;
          const std::uint64_t rtt = f.received_ns - f.message.echo_timestamp_ns;
          summary.rtt.add(rtt);
          sample.rtt_us = static_cast<double>(rtt) * 1e-3;
        }
        if (age != kNoAge) summary.age.add(age);
        sample.age_us = age == kNoAge ? -1.0 : static_cast<double>(age) * 1e-3;
        sample.missed =
            static_cast<std::uint32_t>(k == 0 ? 0 : std::min<std::uint64_t>(k - last_k - 1, UINT32_MAX));
        last_k = k;
        const double t = static_cast<double>(k) * dt;  // true time: k counts skipped deadlines too
        const MasterTick& tick = runner.step(t, dt, f.message, sample);
        link.send(tick.demand);  // zero while not enabled: keeps the slave's watchdog fed with a safe demand
        if (!sample.ok && tick.operator_force.squaredNorm() > 0) ++summary.stale_renders;  // must stay 0
        return runner.conclude(k, t, f.message, sample) ? TickResult::kContinue : TickResult::kFinished;
      },
      realtime.priority);
  loop.start();
  loop.join();
  runner.summarize(summary, loop.ticks());
  summary.priority_applied = loop.priority_applied();
  summary.late_ticks = loop.late_ticks();
  summary.missed_ticks = loop.missed_ticks();
  summary.lateness = loop.lateness();
  summary.duration_s = static_cast<double>(last_k + 1) / realtime.rate_hz;  // wall time, missed deadlines too
  summary.reconnects = link.reconnects();
  return summary;
}

}  // namespace forcelink::master
