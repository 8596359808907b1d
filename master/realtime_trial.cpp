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

TrialSummary run_realtime(RealtimeClient& client, MasterController& controller, const Device& device,
                          const TrialOptions& options, double rate_hz, double watchdog_ms, int priority) {
  TrialSummary summary;
  const auto watchdog_ns = saturating_u64(watchdog_ms * 1e6);
  const auto max_ticks = saturating_u64(options.max_duration_s * rate_hz);
  const char* ended_by = "stopped";  // a literal: no allocation in the loop
  double rtt_us = 0.0;
  std::uint64_t last_echo = 0;
  std::uint64_t last_k = 0;
  std::uint64_t stale_renders = 0;
  FixedRateLoop loop(
      rate_hz,
      [&](std::uint64_t k, double dt) {
        bool fresh = false;
        const RealtimeClient::Feedback& f = client.feedback(&fresh);
        const std::uint64_t now = monotonic_ns();
        const std::uint64_t age = f.valid ? feedback_age_ns(f.message, now) : kNoAge;
        const bool link_ok = f.valid && age <= watchdog_ns;
        if (fresh && f.valid && f.message.echo_timestamp_ns != 0 &&
            f.message.echo_timestamp_ns != last_echo) {
          last_echo = f.message.echo_timestamp_ns;
          const std::uint64_t rtt = f.received_ns - f.message.echo_timestamp_ns;
          summary.rtt.add(rtt);
          rtt_us = static_cast<double>(rtt) * 1e-3;
        }
        if (age != kNoAge) summary.age.add(age);
        const double t = static_cast<double>(k) * dt;  // true time: k counts skipped deadlines too
        const MasterTick tick = controller.step(f.message, link_ok, t, dt);
        client.send(
            tick.demand);  // zero while not enabled: keeps the slave's watchdog fed with a safe demand
        if (!link_ok && tick.operator_force.squaredNorm() > 0) ++stale_renders;  // must stay 0
        TrialRow row = make_row(t, tick, f.message, rtt_us, link_ok);
        row.age_us = age == kNoAge ? -1.0 : static_cast<double>(age) * 1e-3;
        row.missed =
            static_cast<std::uint32_t>(k == 0 ? 0 : std::min<std::uint64_t>(k - last_k - 1, UINT32_MAX));
        last_k = k;
        if (options.sink) options.sink->push(row);
        if (device.finished()) {
          ended_by = device.end_reason();
          return TickResult::kFinished;
        }
        if (k + 1 >= max_ticks) {
          ended_by = "time limit";
          return TickResult::kFinished;
        }
        if (options.stop && options.stop->load(std::memory_order_relaxed)) {
          ended_by = "signal";
          return TickResult::kFinished;
        }
        return TickResult::kContinue;
      },
      priority);
  loop.start();
  loop.join();
  summary.ended_by = ended_by;
  summary.priority_applied = loop.priority_applied();
  summary.ticks = loop.ticks();
  summary.late_ticks = loop.late_ticks();
  summary.missed_ticks = loop.missed_ticks();
  summary.stale_renders = stale_renders;
  summary.lateness = loop.lateness();
  summary.duration_s = static_cast<double>(last_k + 1) / rate_hz;  // wall time, missed deadlines included
  summary.saturations = controller.saturations();
  summary.watchdog_trips = controller.watchdog_trips();
  summary.reconnects = client.reconnects();
  if (options.sink) summary.dropped_rows = options.sink->dropped();
  return summary;
}

}  // namespace forcelink::master
