#pragma once
// A trial in real time: the trial runner on a FixedRateLoop, against a RealtimeLink's mailboxes.
// The watchdog lives here and judges the feedback by its *age*, not by when it arrived: the age is the time
// since the master sent the demand the slave had applied when it produced that feedback (now − its echoed
// timestamp, both on the master's own clock, so no clock offset enters). Feedback older than watchdog_ms —
// or none at all — means link_ok = false, and the controller renders zero force on that very tick. Feedback
// that waited in a congested network or in a paused master's socket buffer is therefore no data.
//
// The loop's ticks are phase-locked to the slave's (master/trial/phase_lock.hpp) unless loop_phase is free: each
// wait the slave reports moves the next deadline, so that the demands reach it just before its tick.
#include "master/trial/realtime_link.hpp"
#include "master/trial/trial.hpp"

namespace forcelink::master {

/// [ns] the age of a feedback at the master's time now_ns (UINT64_MAX: it answers no demand yet).
std::uint64_t feedback_age_ns(const protocol::EnvFeedback& fb, std::uint64_t now_ns) noexcept;

struct RealtimeOptions {
  double rate_hz = 1000.0;
  double watchdog_ms = 25.0;
  int priority = 0;  ///< SCHED_FIFO priority of the loop (0: normal scheduling)
  LoopPhase loop_phase = LoopPhase::kLock;
};

TrialSummary run_realtime(RealtimeLink& link, TrialParts& parts, const TrialOptions& options,
                          const RealtimeOptions& realtime);

}  // namespace forcelink::master
