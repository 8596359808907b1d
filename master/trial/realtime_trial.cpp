#include "master/trial/realtime_trial.hpp"

#include <atomic>
#include <limits>
#include <thread>

#include <spdlog/spdlog.h>

#include "common/rt/clock.hpp"
#include "common/rt/fixed_rate_loop.hpp"
#include "master/trial/phase_lock.hpp"

namespace forcelink::master {

namespace {
/// The age of feedback that answers no demand yet: never fresh.
constexpr std::uint64_t kNoAge = std::numeric_limits<std::uint64_t>::max();
/// The lock's state as the loop publishes it, so that another thread logs its changes (the loop does not
/// log).
struct PublishedLock {
  std::atomic<LockState> state{LockState::kFree};
  std::atomic<LockProblem> problem{LockProblem::kNone};
  std::atomic<double> margin_ns{0}, ppm{0};

  void publish(const PhaseLock& lock) noexcept {
    margin_ns.store(lock.margin_ns(), std::memory_order_relaxed);
    ppm.store(lock.slave_clock_ppm(), std::memory_order_relaxed);
    problem.store(lock.problem(), std::memory_order_relaxed);
    state.store(lock.state(), std::memory_order_release);
  }
};

/// Logs each change of the lock's state, once.
class LockLog {
 public:
  void look(const PublishedLock& p) {
    const LockState now = p.state.load(std::memory_order_acquire);
    if (now == last_) return;
    if (now == LockState::kLocked)
      spdlog::info("phase lock: locked to the slave's tick (margin {:.1f} us, slave clock {:+.1f} ppm)",
                   p.margin_ns.load() * 1e-3, p.ppm.load());
    else if (now == LockState::kFree && p.problem.load() == LockProblem::kNone)
      spdlog::info("phase lock: the link reconnected; acquiring again from the next wait");
    else if (now == LockState::kFree)
      spdlog::warn("phase lock: cannot lock ({}); free running", to_string(p.problem.load()));
    else if (last_ == LockState::kLocked)
      spdlog::warn("phase lock: lost (the slave's tick moved, or the link's timing did); acquiring again");
    last_ = now;
  }

 private:
  LockState last_ = LockState::kFree;
};

/// What the loop itself counted: its priority, its late ticks and skipped deadlines, how late.
void take_loop_figures(TrialSummary& summary, const FixedRateLoop& loop) {
  summary.priority_applied = loop.priority_applied();
  summary.late_ticks = loop.late_ticks();
  summary.missed_ticks = loop.missed_ticks();
  summary.lateness = loop.lateness();
}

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
  const bool locking = realtime.loop_phase == LoopPhase::kLock;
  PhaseLock lock(period_ns_of(realtime.rate_hz), parts.slave_demand_window_ns);
  lock.set_deadbanded(link.silence_allowance_ns() > 0);  // connected by now: either side's deadband is known
  PublishedLock published;
  std::uint64_t reconnects_seen = link.reconnects();
  FixedRateLoop loop(
      realtime.rate_hz,
      [&](std::uint64_t k, double dt) {
        bool fresh = false;
        const RealtimeLink::Feedback& f = link.feedback(&fresh);
        const std::uint64_t now = monotonic_ns();
        const std::uint64_t age = f.valid ? feedback_age_ns(f.message, now) : kNoAge;
        // A fault-flagged feedback is no data (its quantities are zeros), however young.
        sample.ok = f.valid && !f.message.model_fault && age <= watchdog_ns + link.silence_allowance_ns();
        sample.hold_us = f.valid ? f.hold_us : 0;
        const bool answered = fresh && f.valid && f.answers_echo && f.message.echo_timestamp_ns != 0 &&
                              f.message.echo_timestamp_ns != last_echo;
        if (answered) {
          last_echo = f.message.echo_timestamp_ns;
          const std::uint64_t rtt = f.received_ns - f.message.echo_timestamp_ns;
          summary.rtt.add(rtt);
          sample.rtt_us = static_cast<double>(rtt) * 1e-3;
        }
        if (locking && fresh && f.valid) {
          if (const std::uint64_t r = link.reconnects(); r != reconnects_seen) {
            reconnects_seen = r;
            lock.restart();  // another connection: the slave's tick may be anywhere now
          }
          if (answered && f.message.demand_wait_ns != protocol::kNoDemandWait) {
            loop.shift_phase(lock.observe(f.message.demand_wait_ns, f.message.echo_timestamp_ns, now));
          } else {
            lock.observe_without_wait();
          }
          published.publish(lock);
        }
        sample.phase_lock = static_cast<std::uint8_t>(lock.state());
        sample.phase_error_us = lock.phase_error_ns() * 1e-3;
        if (age != kNoAge) summary.age.add(age);
        sample.age_us = age == kNoAge ? -1.0 : static_cast<double>(age) * 1e-3;
        sample.missed =
            static_cast<std::uint32_t>(k == 0 ? 0 : std::min<std::uint64_t>(k - last_k - 1, UINT32_MAX));
        last_k = k;
        const double t = static_cast<double>(k) * dt;  // true time: k counts skipped deadlines too
        // The step spans every period since the last one: a velocity estimated over a skipped deadline by
        // one period read twice the hand's speed (a force spike the operator feels, and a deadband sample
        // sent for nothing), the passivity ports lost that travel's work, a simulated hand fell behind t.
        const double elapsed = static_cast<double>(sample.missed + 1) * dt;
        const MasterTick& tick = runner.step(t, elapsed, f.message, sample);
        link.send(tick.demand);  // zero while not enabled: keeps the slave's watchdog fed with a safe demand
        if (!sample.ok && tick.operator_force.squaredNorm() > 0) ++summary.stale_renders;  // must stay 0
        return runner.conclude(k, t, f.message, sample) ? TickResult::kContinue : TickResult::kFinished;
      },
      realtime.priority);
  loop.start();
  LockLog log;
  while (loop.running()) {
    if (locking) log.look(published);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  loop.join();
  parts.rig.device->deactivate();  // between here and the device's close no tick renders
  runner.summarize(summary, loop.ticks());
  summary.phase = lock.report(locking);
  take_loop_figures(summary, loop);
  summary.duration_s = static_cast<double>(last_k + 1) / realtime.rate_hz;  // wall time, missed deadlines too
  summary.reconnects = link.reconnects();
  summary.deadband = link.deadband_counts();
  summary.slave_passivity_ticks = link.slave_passivity_ticks();
  return summary;
}

}  // namespace forcelink::master
