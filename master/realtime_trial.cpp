#include "master/realtime_trial.hpp"

#include "common/clock.hpp"
#include "common/fixed_rate_loop.hpp"

namespace forcelink::master {

TrialSummary run_realtime(RealtimeClient& client, MasterController& controller, const Device& device,
                          const TrialOptions& options, double rate_hz, double watchdog_ms, int priority) {
  TrialSummary summary;
  const auto watchdog_ns = static_cast<std::uint64_t>(watchdog_ms * 1e6);
  const auto max_ticks = static_cast<std::uint64_t>(options.max_duration_s * rate_hz);
  const char* ended_by = "stopped";  // a literal: no allocation in the loop
  double rtt_us = 0.0;
  std::uint64_t last_echo = 0;
  FixedRateLoop loop(
      rate_hz,
      [&](std::uint64_t k, double dt) {
        bool fresh = false;
        const RealtimeClient::Feedback& f = client.feedback(&fresh);
        const std::uint64_t now = monotonic_ns();
        const bool link_ok = f.valid && now - f.received_ns <= watchdog_ns;
        if (fresh && f.valid && f.message.echo_timestamp_ns != 0 &&
            f.message.echo_timestamp_ns != last_echo) {
          last_echo = f.message.echo_timestamp_ns;
          const std::uint64_t rtt = f.received_ns - f.message.echo_timestamp_ns;
          summary.rtt.add(rtt);
          rtt_us = static_cast<double>(rtt) * 1e-3;
        }
        const double t = static_cast<double>(k) * dt;
        const MasterTick tick = controller.step(f.message, link_ok, t, dt);
        client.send(
            tick.demand);  // zero while not enabled: keeps the slave's watchdog fed with a safe demand
        if (options.sink) options.sink->push(make_row(t, tick, f.message, rtt_us, link_ok));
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
  summary.lateness = loop.lateness();
  summary.duration_s = static_cast<double>(summary.ticks) / rate_hz;
  summary.saturations = controller.saturations();
  summary.watchdog_trips = controller.watchdog_trips();
  summary.reconnects = client.reconnects();
  if (options.sink) summary.dropped_rows = options.sink->dropped();
  return summary;
}

}  // namespace forcelink::master
