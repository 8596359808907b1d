#pragma once
// Running a trial: a device (and what drives it) and the master controller, stepped against a link until
// the scenario is over, the time limit passes, or a stop is asked for. One runner holds the tick's body, the
// end conditions and the summary; two drivers feed it: run_lockstep (any LockstepLink, TCP or in process:
// one demand, one answer) and run_realtime (any RealtimeLink on a fixed-rate loop, master/realtime_trial).
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "common/model/task.hpp"
#include "common/rt/latency_histogram.hpp"
#include "common/trial/deadband_link.hpp"
#include "common/trial/lockstep_link.hpp"
#include "common/trial/trial_row.hpp"
#include "master/control/master_controller.hpp"
#include "master/trial/master_config.hpp"
#include "master/trial/trial_end.hpp"

namespace forcelink::master {

struct TrialOptions {
  double dt = 0.001;                        ///< [s] control period
  double max_duration_s = 180.0;            ///< [s]
  const std::atomic<bool>* stop = nullptr;  ///< set by a signal handler
  RowSink* sink = nullptr;                  ///< the recording, if any
  LinkDelayConfig delay;                    ///< lockstep only: the link emulated with this delay
  DeadbandConfig deadband;                  ///< lockstep: the master's F_s deadband (docs/DATA_REDUCTION.md)
};

struct TrialSummary {
  std::uint64_t ticks = 0;
  std::uint64_t late_ticks = 0;
  std::uint64_t saturations = 0;
  std::uint64_t watchdog_trips = 0;
  std::uint64_t reconnects = 0;
  std::uint64_t dropped_rows = 0;
  std::uint64_t missed_ticks = 0;     ///< real time only: deadlines skipped because the loop fell behind
  std::uint64_t stale_renders = 0;    ///< real time only: ticks that rendered force on stale data (must be 0)
  /// Frames each way and the longest holds (lockstep with a deadband: the DeadbandLink's counts; real time:
  /// the master's own, the slave's feedback as it arrived). Empty: no deadband either way.
  std::optional<DeadbandCounts> deadband;
  /// Lockstep only: the most energy the link had created at any tick, W_out − W_in over both channels with
  /// every side's energy as it was at that tick (not as the delayed feedback told it) [J]; ≤ 0: passive.
  double peak_created_j = 0;
  LatencyHistogram rtt;               ///< [ns] demand sent → its feedback received
  LatencyHistogram age;               ///< [ns] real time only: each tick's age of the feedback it acted on
  LatencyHistogram device_age;        ///< [ns] each tick's age of the device's measurement (if it has one)
  LatencyHistogram lateness;          ///< [ns] real time only: each tick's wake-up after its deadline
  double duration_s = 0.0;            ///< [s] simulated (lockstep) or wall-clock (real time) length
  bool priority_applied = false;      ///< real time only: the loop got the SCHED_FIFO priority it asked for
  EndReason end_reason = EndReason::kStopped;  ///< how it ended (what the exit code follows)
  std::string ended_by;  ///< its words: "task finished", "time limit", "signal", "device lost: ...", …
  bool completed_task = false;  ///< the ending was the task finished (TrialEnd::task_finished)
  LinkEnergy energy;                  ///< the channels' energies at the end, as the master knew them
  std::uint64_t passivity_ticks = 0;  ///< ticks the master's passivity controller damped F_e
  /// Ticks the slave's controller damped F_s (or the coupling's τ_s), where the link could see them (in
  /// process); over TCP none: the slave logs its own.
  std::optional<std::uint64_t> slave_passivity_ticks;
  std::optional<PhaseReport> phase;   ///< real time only: how the loop's phase lock did

  /// The operator completed the task (not a time limit, a signal or lost control).
  [[nodiscard]] bool task_finished() const { return completed_task; }

  /// The one-line summary the daemon prints.
  [[nodiscard]] std::string line() const;
  /// "created X J", or why the link's energy is not known.
  [[nodiscard]] std::string energy_text() const;
  /// The frames each way with the deadband ("" without one).
  [[nodiscard]] std::string deadband_text() const;
  /// " (TDPA damped N ticks: M at the master, S at the slave)", or empty when no controller acted.
  [[nodiscard]] std::string passivity_text() const;
};

/// What a trial drives: the device, what drives it, and the controller between it and the link.
struct TrialParts {
  TrialParts(Rig rig_, const MappingConfig& mapping, PassivityMode passivity = PassivityMode::kNone,
             std::optional<EnergyPorts> ports = {})
      : rig(std::move(rig_)), controller(mapping, rig.device->limits(), passivity, ports) {}
  Rig rig;
  MasterController controller;
  /// [ns] how long before its tick the slave steps a demand on arrival (its Welcome's demand_window_s; 0:
  /// it waits for the tick): the phase lock's margin then costs no delay (master/trial/phase_lock.hpp).
  std::uint64_t slave_demand_window_ns = 0;
};

/// The Welcome's demand_window_s [ns]; 0 when absent, or when it is not within [0, half the period] (a value
/// from the wire: it must not widen the lock's aim beyond a quarter period).
std::uint64_t slave_demand_window_ns(const protocol::Welcome& welcome);

/// Throws ConfigError when the slave closes the coupling itself (its Welcome names K_f and B_f) and the
/// master's mapping is not that same coupling.
void check_coupling_agrees(const MappingConfig& mapping, const protocol::Welcome& welcome);

/// Throws ConfigError when the master's deadband meets a slave that closes the coupling itself, or when the
/// slave's F_e deadband keeps silent (its keep-alive interval) not shorter than this master's watchdog_ms.
void check_deadband_agrees(const MasterConfig& config, const protocol::Welcome& welcome);

/// Throws ConfigError when the two sides do not agree on passivity control (the Welcome's passivity_tdpa),
/// or the master asks for TDPA on a mapping it is not built for.
void check_passivity_agrees(const MasterConfig& config, const protocol::Welcome& welcome);

/// The task of the config (its task_file, or the built-in rectangle).
TaskConfig load_task(const MasterConfig& config);

/// Configures the device the config names, before any network step: a hardware kind checks its files,
/// permissions and the device's presence (master/device.hpp, the lifecycle). Throws ConfigError /
/// DeviceError.
ConfiguredDevicePtr configure_device(const MasterConfig& config);

/// Activates the configured device for the slave described by `welcome` and a control period dt [s], with
/// its controller: what forcelink-master, forcelink-study and forcelink-bench all run. `realtime`: for
/// run_realtime (a device may run its I/O on a thread of its own). Throws ConfigError / DataError /
/// DeviceError.
TrialParts make_trial_parts(const MasterConfig& config, ConfiguredDevicePtr configured,
                            const protocol::Welcome& welcome, double dt, bool realtime = false);
/// Both steps at once, for a caller that reached the slave already (tests, the study, the bench).
TrialParts make_trial_parts(const MasterConfig& config, const protocol::Welcome& welcome, double dt,
                            bool realtime = false);

/// How the link looked on one tick: its health and the recording's link columns.
struct LinkSample {
  bool ok = true;               ///< the feedback is fresh: the controller may act on it
  double rtt_us = 0.0;          ///< round trip of the latest answered demand
  double age_us = 0.0;          ///< the feedback's age (−1: none answers a demand yet; lockstep: 0)
  std::uint32_t missed = 0;     ///< deadlines skipped right before this tick
  std::uint8_t phase_lock = 0;  ///< real time: LockState (master/trial/phase_lock.hpp)
  double phase_error_us = 0;    ///< real time: the latest demand's arrival against its aim
  double hold_us = 0;           ///< how long ago the slave sent the F_e held here as a sample (its deadband)
};

/// The body of every tick, the end conditions and the summary, for both drivers.
class TrialRunner {
 public:
  TrialRunner(TrialParts& parts, const TrialOptions& options, std::uint64_t max_ticks);

  /// The tick at time t: the scenario sees the feedback, the device is read, the controller steps and the
  /// device renders. The demand to send is in the result.
  const MasterTick& step(double t, double dt, const protocol::EnvFeedback& feedback,
                         const LinkSample& link) noexcept;
  /// After the demand is on its way: the tick's row is recorded and the end conditions are checked for tick
  /// k. Returns false when the trial is over (ended() says why).
  bool conclude(std::uint64_t k, double t, const protocol::EnvFeedback& feedback,
                const LinkSample& link) noexcept;
  [[nodiscard]] const TrialEnd& ended() const noexcept { return ended_; }
  /// Fills what every trial reports: how it ended, ticks, saturations, watchdog trips, dropped rows.
  void summarize(TrialSummary& summary, std::uint64_t ticks) const;

 private:
  TrialParts& parts_;
  const TrialOptions& options_;
  std::uint64_t max_ticks_;
  MasterTick last_;
  double device_age_us_ = -1;  // the handle's age this tick (−1: the device does not measure it)
  LatencyHistogram device_age_;
  TrialEnd ended_;
};

TrialRow make_row(double t, const MasterTick& tick, const protocol::EnvFeedback& fb, const LinkSample& link,
                  double device_age_us = -1);

TrialSummary run_lockstep(LockstepLink& link, TrialParts& parts, const TrialOptions& options);

}  // namespace forcelink::master
