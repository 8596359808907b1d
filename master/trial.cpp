#include "master/trial.hpp"

#include <cstdio>

#include "common/rt/clock.hpp"

namespace forcelink::master {

std::string TrialSummary::line() const {
  char buf[512];
  std::snprintf(
      buf, sizeof buf,
      "trial: %s after %.2f s; ticks %llu, late %llu, saturations %llu, watchdog trips %llu, reconnects "
      "%llu, "
      "RTT p50 %.1f us p99 %.1f us, age p99 %.1f us, stale renders %llu, missed %llu%s",
      ended_by.c_str(), duration_s, static_cast<unsigned long long>(ticks),
      static_cast<unsigned long long>(late_ticks), static_cast<unsigned long long>(saturations),
      static_cast<unsigned long long>(watchdog_trips), static_cast<unsigned long long>(reconnects),
      static_cast<double>(rtt.quantile(0.5)) * 1e-3, static_cast<double>(rtt.quantile(0.99)) * 1e-3,
      static_cast<double>(age.quantile(0.99)) * 1e-3, static_cast<unsigned long long>(stale_renders),
      static_cast<unsigned long long>(missed_ticks),
      dropped_rows ? (", recording dropped " + std::to_string(dropped_rows) + " rows").c_str() : "");
  return buf;
}

TrialRow make_row(double t, const MasterTick& tick, const protocol::EnvFeedback& fb, double rtt_us,
                  bool link_ok) {
  TrialRow r;
  r.t_s = t;
  r.master_position_m = tick.demand.master_position_m;
  r.master_velocity_mps = tick.demand.master_velocity_mps;
  r.demand_n = tick.demand.force_n;
  r.env_force_n = fb.env_force_n;
  r.operator_force_n = to_wire(tick.operator_force);
  r.slave_position_m = fb.slave_position_m;
  r.slave_velocity_mps = fb.slave_velocity_mps;
  r.contact = fb.in_contact ? 1 : 0;
  r.depth_m = fb.depth_m;
  r.rtt_us = rtt_us;
  r.engagement = static_cast<std::uint8_t>(tick.engagement);
  r.saturated = tick.saturated ? 1 : 0;
  r.link_ok = link_ok ? 1 : 0;
  return r;
}

TrialSummary run_lockstep(LockstepLink& link, MasterController& controller, const Device& device,
                          const TrialOptions& options) {
  TrialSummary summary;
  // One zero step first: the master learns the slave's state before it computes its first demand.
  protocol::EnvFeedback fb = link.exchange(protocol::ForceDemand{}, 0);
  double rtt_us = 0.0;
  const auto max_ticks = saturating_u64(options.max_duration_s / options.dt);
  for (std::uint64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) * options.dt;
    const MasterTick tick = controller.step(fb, true, t, options.dt);
    if (options.sink) options.sink->push(make_row(t, tick, fb, rtt_us, true));
    summary.ticks = k + 1;
    if (device.finished()) {
      summary.ended_by = device.end_reason();
      break;
    }
    if (k + 1 >= max_ticks) {
      summary.ended_by = "time limit";
      break;
    }
    if (options.stop && options.stop->load(std::memory_order_relaxed)) {
      summary.ended_by = "signal";
      break;
    }
    const std::uint64_t sent = monotonic_ns();
    fb = link.exchange(tick.demand, sent);
    const std::uint64_t rtt = monotonic_ns() - sent;
    summary.rtt.add(rtt);
    rtt_us = static_cast<double>(rtt) * 1e-3;
  }
  summary.duration_s = static_cast<double>(summary.ticks) * options.dt;
  summary.saturations = controller.saturations();
  summary.watchdog_trips = controller.watchdog_trips();
  if (options.sink) summary.dropped_rows = options.sink->dropped();
  return summary;
}

}  // namespace forcelink::master
