#pragma once
// How a trial ended, and how forcelink-master exits for it: enums that carry their text, so that no caller
// tells one ending from another by the words of its message (ruckig's result enums, with the words beside).
#include <cstdint>

#include "common/rt/fault.hpp"
#include "master/devices/scenario_end.hpp"

namespace forcelink::master {

/// What the master's process returns (run_main adds 2 for a configuration error and 3 for a device that
/// cannot be used, both thrown before any trial: common/app/cli.hpp).
enum class ExitCode : int {
  kSuccess = 0,
  kFailure = 1,  ///< the trial ran, and the device or the recording failed
};

enum class EndReason : std::uint8_t {
  kStopped,       ///< the runner never concluded a tick
  kScenarioOver,  ///< the scenario's own end (task finished, lost control, …): TrialEnd::scenario says which
  kTimeLimit,     ///< max_duration_s, or --duration, passed
  kSignal,        ///< SIGINT, SIGTERM, SIGHUP, SIGQUIT or SIGTSTP (master/stop_signals.hpp)
  kDeviceFault,   ///< the device's fault() ("device lost: …", "device fault: …"): TrialEnd::fault says which
};

/// The ending and its words: for kScenarioOver and kDeviceFault those of whoever ended it, for the others
/// the reason's own (to_string). A literal or a string that outlives the trial: no allocation in the loop.
struct TrialEnd {
  EndReason reason = EndReason::kStopped;
  const char* text = "stopped";
  ScenarioOutcome scenario = ScenarioOutcome::kTaskFinished;  ///< kScenarioOver: which end
  FaultKind fault = FaultKind::kNone;                         ///< kDeviceFault: which fault

  /// The operator completed the task (not a time limit, a signal, a fault or lost control).
  [[nodiscard]] constexpr bool task_finished() const noexcept {
    return reason == EndReason::kScenarioOver && scenario == ScenarioOutcome::kTaskFinished;
  }
};

/// The words of a reason that has no source of its own ("time limit", "signal", …).
constexpr const char* to_string(EndReason r) noexcept {
  switch (r) {
    case EndReason::kStopped:
      return "stopped";
    case EndReason::kScenarioOver:
      return "scenario over";
    case EndReason::kTimeLimit:
      return "time limit";
    case EndReason::kSignal:
      return "signal";
    case EndReason::kDeviceFault:
      return "device fault";
  }
  return "stopped";
}

constexpr TrialEnd trial_end(EndReason r) noexcept {
  return {r, to_string(r)};
}
constexpr TrialEnd trial_end(const ScenarioEnd& e) noexcept {
  return {EndReason::kScenarioOver, e.text, e.outcome};
}
constexpr TrialEnd trial_end(const Fault& f) noexcept {
  return {EndReason::kDeviceFault, f.text, ScenarioOutcome::kTaskFinished, f.kind};
}

/// A device that failed fails the process (a script that runs a trial must see it); every other ending is
/// the trial's own business and exits 0.
constexpr ExitCode exit_code(EndReason r) noexcept {
  return r == EndReason::kDeviceFault ? ExitCode::kFailure : ExitCode::kSuccess;
}

}  // namespace forcelink::master
