#pragma once
// Running a trial: the master controller stepped against a link until the device's script is over, the time
// limit passes, or a stop is asked for. run_lockstep drives any LockstepLink (TCP or in process) one demand,
// one answer at a time; the daemon's real-time mode (master/realtime_trial) uses the same rows and summary.
#include <atomic>
#include <cstdint>
#include <string>

#include "common/rt/latency_histogram.hpp"
#include "common/trial/lockstep_link.hpp"
#include "common/trial/trial_row.hpp"
#include "master/master_controller.hpp"

namespace forcelink::master {

struct TrialOptions {
  double dt = 0.001;                        ///< [s] control period
  double max_duration_s = 180.0;            ///< [s]
  const std::atomic<bool>* stop = nullptr;  ///< set by a signal handler
  RowSink* sink = nullptr;                  ///< the recording, if any
};

struct TrialSummary {
  std::uint64_t ticks = 0;
  std::uint64_t late_ticks = 0;
  std::uint64_t saturations = 0;
  std::uint64_t watchdog_trips = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t dropped_rows = 0;
  std::uint64_t missed_ticks = 0;   ///< real time only: deadlines skipped because the loop fell behind
  std::uint64_t stale_renders = 0;  ///< real time only: ticks that rendered force on stale data (must be 0)
  LatencyHistogram rtt;             ///< [ns] demand sent → its feedback received
  LatencyHistogram age;             ///< [ns] real time only: each tick's age of the feedback it acted on
  LatencyHistogram lateness;        ///< [ns] real time only: each tick's wake-up after its deadline
  double duration_s = 0.0;          ///< [s] simulated (lockstep) or wall-clock (real time) length
  bool priority_applied = false;    ///< real time only: the loop got the SCHED_FIFO priority it asked for
  std::string ended_by;             ///< "task finished", "time limit", "signal", "link lost: ..."

  /// The operator completed the task (not a time limit, a signal or lost control).
  [[nodiscard]] bool task_finished() const { return ended_by == "task finished"; }

  /// The one-line summary the daemon prints.
  [[nodiscard]] std::string line() const;
};

TrialRow make_row(double t, const MasterTick& tick, const protocol::EnvFeedback& fb, double rtt_us,
                  bool link_ok);

TrialSummary run_lockstep(LockstepLink& link, MasterController& controller, const Device& device,
                          const TrialOptions& options);

}  // namespace forcelink::master
