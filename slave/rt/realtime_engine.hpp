#pragma once
// The slave's real-time side: its own thread stepping the shared environment at a fixed rate, the latest
// demand in through a lock-free mailbox and each step's feedback out to a FeedbackSink. It knows nothing of
// the network: no socket, no Asio, no connection (scripts/check-rt-includes holds every file under an rt/
// folder to that); the slave's network side implements the sink (slave/realtime_feedback.hpp).
//
// A model's step may come forward to the demand: one that arrives within demand_window_us before the tick
// is stepped at once, on the network thread, and the tick then finds its period stepped. The master's phase
// lock aims its demands a margin before the tick (master/trial/phase_lock.hpp); without this the demand would sit
// out that margin, which is pure delay. Steps stay one per period of the slave's clock, each at most the
// window early. A hardware slave samples on its clock alone.
//
// No lock the loop can block on: a period is claimed by an atomic compare-and-swap (whoever claims it steps
// it), the step itself is one thread's at a time through a StepTurn (the loop hands its step over rather
// than wait), and a lent hardware environment's lease is only ever try-locked by the loop.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include "common/rt/fixed_rate_loop.hpp"
#include "common/rt/latest_value.hpp"
#include "protocol/messages.hpp"
#include "slave/rt/engine_settings.hpp"
#include "slave/rt/feedback_sink.hpp"
#include "slave/rt/hardware_lease.hpp"
#include "slave/model_environment.hpp"
#include "slave/rt/step_turn.hpp"
#include "slave/slave_core.hpp"

namespace forcelink::slave {

class RealtimeEngine {
 public:
  /// `sink` outlives the engine; it hears each step's feedback.
  RealtimeEngine(const EngineSettings& settings, std::unique_ptr<Environment> environment, FeedbackSink& sink);
  ~RealtimeEngine();

  /// Activates a hardware environment (throws DeviceError), then starts the loop.
  void start();
  /// Stops the loop, then deactivates a hardware environment (0 V out after the last step).
  void stop();

  // Network thread only.
  /// queued_ns: how long the demand waited on its way beyond the fastest one (OneWayDelay); it counts
  /// toward the demand's age, which the watchdog judges.
  void set_demand(const protocol::ForceDemand& demand, std::uint32_t sequence, std::uint64_t timestamp_ns,
                  std::uint64_t queued_ns = 0);
  void controller_left();

  [[nodiscard]] std::uint64_t watchdog_trips() const { return trips_.load(std::memory_order_relaxed); }
  /// Periods the loop left unstepped rather than wait (StepTurn: the network thread held a step of the loop's
  /// for a whole period).
  [[nodiscard]] std::uint64_t skipped_steps() const { return turn_.skipped(); }
  [[nodiscard]] std::uint64_t period_ns() const { return period_ns_; }
  /// [ns] how long before its tick a demand is stepped on arrival (0: never; always 0 for hardware).
  [[nodiscard]] std::uint64_t demand_window_ns() const { return window_ns_; }
  [[nodiscard]] const FixedRateLoop& loop() const { return loop_; }
  /// The environment the loop steps (its name and parameters are fixed: safe to read from any thread).
  [[nodiscard]] const Environment& environment() const { return core_.environment(); }
  /// The environment as hardware, or null for a model (whose lockstep controllers get copies).
  [[nodiscard]] const HardwareEnvironment* hardware() const { return hardware_; }
  /// What a lockstep controller steps (network thread): a fresh copy of the environment, or, for hardware,
  /// the loop's own, lent. While the lease lasts the loop does not step it — unless the borrower leaves it
  /// unstepped for longer than the watchdog: then the loop steps it at zero demand (0 V), as it would for a
  /// silent realtime controller. Dropping the lease gives it back. One lease at a time.
  [[nodiscard]] std::unique_ptr<Environment> lockstep_environment();
  /// Network thread, before the process stops (SIGTSTP): a hardware environment to 0 V with its amplifier
  /// disabled, and neither the loop nor a borrower steps it until resume(), which enables it again (at 0 V
  /// until the next step; a demand that waited out the stop is stale and zeroed). Nothing for a model.
  void suspend();
  void resume();

 private:
  struct DemandSample {
    protocol::ForceDemand demand;
    std::uint32_t sequence = 0;
    std::uint64_t timestamp_ns = 0;
    std::uint64_t received_ns = 0;
    std::uint64_t queued_ns = 0;
    bool controller_present = false;
  };
  /// One step's inputs, as the loop hands them over.
  struct Step {
    DemandSample demand;
    std::uint64_t tick_ns = 0;
  };

  TickResult tick() noexcept;
  /// Claims period `due` for one step: false when it is stepped (or claimed) already.
  bool claim(std::uint64_t due) noexcept;
  /// The network thread's step brought forward, and any step the loop handed over meanwhile.
  void step_early(const DemandSample& d, std::uint64_t due) noexcept;
  /// One step with demand d; tick_ns: the time of the tick it stands for (the feedback reports the demand's
  /// wait until then). The turn's holder only.
  void step(const DemandSample& d, std::uint64_t tick_ns) noexcept;
  /// True when the loop must leave a lent hardware environment to its borrower this tick.
  bool lent_out(std::unique_lock<std::mutex>& hold) noexcept;

  SlaveCore core_;
  HardwareEnvironment* hardware_;  ///< the environment as hardware (its lease, its lifecycle), or null
  ModelEnvironment* model_;        ///< the environment as a model (copied for lockstep), or null
  bool activated_ = false;         ///< start() activated the hardware, and stop() has not deactivated it
  std::unique_lock<std::mutex> suspended_;  ///< the lease's lock, held from suspend() to resume()
  std::uint64_t period_ns_;
  std::uint64_t watchdog_ns_;
  FeedbackSink& sink_;
  LatestValue<DemandSample> demand_box_;
  std::atomic<std::uint64_t> trips_{0};
  std::uint64_t window_ns_;                       // 0: every step at its tick
  double period_s_;                               // the model's dt [s]
  std::atomic<std::uint64_t> stepped_due_{0};     // the deadline whose period is claimed
  StepTurn<Step> turn_;                           // who steps now: the loop, or the network thread
  bool was_zeroed_ = true;                        // the turn's holder's
  std::uint64_t applied_received_ns_ = 0;         // the turn's holder's: the arrival of the demand last applied
  FixedRateLoop loop_;
};

}  // namespace forcelink::slave
